#pragma once
// PointToPointSimilarityErrorMinimizer: rotation, translation and one uniform scale, weighted closed form
// (Umeyama 1991). The step is p -> delta * (scale * p) (MinimizerResult).
#include <memory>

#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

class PointToPointSimilarityErrorMinimizer : public ErrorMinimizer {
 public:
  explicit PointToPointSimilarityErrorMinimizer(double degeneracy_threshold);
  static ModuleSpec spec();
  static std::unique_ptr<ErrorMinimizer> create(const Params& params);

  std::string name() const override { return "PointToPointSimilarityErrorMinimizer"; }
  // Rotation and its degenerate cases as PointToPointErrorMinimizer; scale = tr(R^T H) / sum w |p - mean p|^2;
  // scale 1 when the reading points coincide or the scale comes out non-positive (reported as degenerate).
  MinimizerResult solve(const MatchedPairs& pairs) const override;

 private:
  double threshold_;
};

}  // namespace robicp
