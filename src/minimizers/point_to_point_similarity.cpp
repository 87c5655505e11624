// PointToPointSimilarityErrorMinimizer: min sum w |s R p + t - q|^2 in closed form (Umeyama 1991).
#include "robicp/minimizers/point_to_point_similarity.hpp"

#include "procrustes.hpp"

namespace robicp {

PointToPointSimilarityErrorMinimizer::PointToPointSimilarityErrorMinimizer(double degeneracy_threshold)
    : threshold_(degeneracy_threshold) {}

// libpointmatcher's module has no parameter; degeneracyThreshold is robicp's, as for PointToPointErrorMinimizer.
ModuleSpec PointToPointSimilarityErrorMinimizer::spec() {
  return {"PointToPointSimilarityErrorMinimizer",
          "Point-to-point error |sRp+t-q| with one uniform scale s, weighted closed form (Umeyama 1991); the "
          "registration's scale is reported beside its rigid transform",
          {double_param("degeneracyThreshold", 1e-3,
                        "Points count as collinear when the second singular value of the weighted cross-covariance "
                        "is below this fraction of the first",
                        0, 1, false, true)}};
}

std::unique_ptr<ErrorMinimizer> PointToPointSimilarityErrorMinimizer::create(const Params& p) {
  return std::make_unique<PointToPointSimilarityErrorMinimizer>(p.get_double("degeneracyThreshold"));
}

MinimizerResult PointToPointSimilarityErrorMinimizer::solve(const MatchedPairs& pairs) const {
  return procrustes_step(pairs, threshold_, true, name());
}

}  // namespace robicp
