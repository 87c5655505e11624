#pragma once
// PointToPointWithCovErrorMinimizer: PointToPointErrorMinimizer's step and the covariance of its estimate
// from range noise of standard deviation sensorStdDev on every matched point (Censi 2007).
#include <memory>

#include "robicp/minimizers/point_to_point.hpp"

namespace robicp {

class PointToPointWithCovErrorMinimizer : public ErrorMinimizer {
 public:
  PointToPointWithCovErrorMinimizer(double degeneracy_threshold, double sensor_std_dev);
  static ModuleSpec spec();
  static std::unique_ptr<ErrorMinimizer> create(const Params& params);

  std::string name() const override { return "PointToPointWithCovErrorMinimizer"; }
  MinimizerResult solve(const MatchedPairs& pairs) const override { return rigid_.solve(pairs); }
  // Empty when the Hessian is singular (fewer than 3 pairs, all points on one line through the origin...).
  std::optional<Matrix6d> covariance(const MatchedPairs& pairs, const MinimizerResult& step) const override;

 private:
  PointToPointErrorMinimizer rigid_;
  double std_dev_;
};

}  // namespace robicp
