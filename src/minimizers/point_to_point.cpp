// PointToPointErrorMinimizer: weighted closed form of min sum w |R p + t - q|^2 (Umeyama 1991; paper Eq. 3).
#include "robicp/minimizers/point_to_point.hpp"

#include "procrustes.hpp"

namespace robicp {

PointToPointErrorMinimizer::PointToPointErrorMinimizer(double degeneracy_threshold)
    : threshold_(degeneracy_threshold) {}

ModuleSpec PointToPointErrorMinimizer::spec() {
  return {"PointToPointErrorMinimizer",
          "Point-to-point error |Rp+t-q|, weighted closed form (Umeyama 1991); collinear or too few points are "
          "reported and the rotation about the line is left unchanged",
          {double_param("degeneracyThreshold", 1e-3,
                        "Points count as collinear when the second singular value of the weighted cross-covariance "
                        "is below this fraction of the first",
                        0, 1, false, true)}};
}

std::unique_ptr<ErrorMinimizer> PointToPointErrorMinimizer::create(const Params& p) {
  return std::make_unique<PointToPointErrorMinimizer>(p.get_double("degeneracyThreshold"));
}

MinimizerResult PointToPointErrorMinimizer::solve(const MatchedPairs& pairs) const {
  return procrustes_step(pairs, threshold_, false, name());
}

}  // namespace robicp
