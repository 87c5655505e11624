#include "robicp/outliers/min_dist.hpp"

#include <limits>

#include "outliers/filter_checks.hpp"

namespace robicp {

MinDistOutlierFilter::MinDistOutlierFilter(double min_dist) : min_dist_(filter_checks::to_float_threshold(min_dist)) {
  filter_checks::require(min_dist > 0, "MinDistOutlierFilter", "parameter 'minDist' must be > 0");
}

void MinDistOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState&, Eigen::ArrayXf& weights) const {
  if (filter_checks::nothing_to_do("MinDistOutlierFilter", errors, weights)) return;
  for (Eigen::Index i = 0; i < errors.size(); ++i) weights[i] *= errors[i] >= min_dist_ ? 1.f : 0.f;
}

ModuleSpec MinDistOutlierFilter::spec() {
  const double inf = std::numeric_limits<double>::infinity();
  return {"MinDistOutlierFilter",
          "Hard rejection of matches closer than a fixed distance",
          {double_param("minDist", 1.0, "keep matches with distance >= minDist (m)", 0, inf, true, false)}};
}

std::unique_ptr<OutlierFilter> MinDistOutlierFilter::create(const Params& p) {
  return std::make_unique<MinDistOutlierFilter>(p.get_double("minDist"));
}

}  // namespace robicp
