#include "robicp/error.hpp"
#include "robicp/outliers/outlier_filter.hpp"

namespace robicp {

const Eigen::MatrixXf& MatchView::descriptor(bool of_reading, const std::string& name, const std::string& user) const {
  if (const auto* all = of_reading ? reading_descriptors : reference_descriptors) {
    const auto it = all->find(name);
    if (it != all->end()) return it->second;
  }
  throw Error(user + ": the " + (of_reading ? "reading" : "reference") + "'s descriptor '" + name +
              "' is not among the matched pairs' descriptors");
}

}  // namespace robicp
