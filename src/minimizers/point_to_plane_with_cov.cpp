// PointToPlaneWithCovErrorMinimizer: the point-to-plane step and its covariance (Censi 2007).
#include "robicp/minimizers/point_to_plane_with_cov.hpp"

#include "censi_covariance.hpp"

namespace robicp {

PointToPlaneWithCovErrorMinimizer::PointToPlaneWithCovErrorMinimizer(bool force2D, bool force4DOF,
                                                                     double degeneracy_threshold, double sensor_std_dev)
    : plane_(force2D, force4DOF, degeneracy_threshold),
      force2D_(force2D),
      force4DOF_(force4DOF),
      std_dev_(sensor_std_dev) {}

ModuleSpec PointToPlaneWithCovErrorMinimizer::spec() {
  return with_covariance(PointToPlaneErrorMinimizer::spec(), "PointToPlaneWithCovErrorMinimizer");
}

std::unique_ptr<ErrorMinimizer> PointToPlaneWithCovErrorMinimizer::create(const Params& p) {
  return std::make_unique<PointToPlaneWithCovErrorMinimizer>(p.get_bool("force2D"), p.get_bool("force4DOF"),
                                                             p.get_double("degeneracyThreshold"),
                                                             p.get_double("sensorStdDev"));
}

std::optional<Matrix6d> PointToPlaneWithCovErrorMinimizer::covariance(const MatchedPairs& pairs,
                                                                      const MinimizerResult& step) const {
  if (!pairs.reference_normals) return std::nullopt;
  const FreeDofs free = force2D_ ? FreeDofs::XYYaw : force4DOF_ ? FreeDofs::XYZYaw : FreeDofs::All;
  return point_to_plane_covariance(pairs, step.delta, force2D_, free, std_dev_);
}

}  // namespace robicp
