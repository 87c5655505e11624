#pragma once
// PointToPlaneWithCovErrorMinimizer: PointToPlaneErrorMinimizer's step and the covariance of its estimate
// from range noise of standard deviation sensorStdDev on every matched point (Censi 2007).
#include <memory>

#include "robicp/minimizers/point_to_plane.hpp"

namespace robicp {

class PointToPlaneWithCovErrorMinimizer : public ErrorMinimizer {
 public:
  PointToPlaneWithCovErrorMinimizer(bool force2D, bool force4DOF, double degeneracy_threshold, double sensor_std_dev);
  static ModuleSpec spec();
  static std::unique_ptr<ErrorMinimizer> create(const Params& params);

  std::string name() const override { return "PointToPlaneWithCovErrorMinimizer"; }
  bool needs_reference_normals() const override { return true; }
  MinimizerResult solve(const MatchedPairs& pairs) const override { return plane_.solve(pairs); }
  // Over the solved DoFs (force2D: rz, tx, ty; force4DOF: rz, tx, ty, tz; the others have zero variance).
  // Empty when the Hessian is singular there.
  std::optional<Matrix6d> covariance(const MatchedPairs& pairs, const MinimizerResult& step) const override;

 private:
  PointToPlaneErrorMinimizer plane_;
  bool force2D_, force4DOF_;
  double std_dev_;
};

}  // namespace robicp
