// PointToPointWithCovErrorMinimizer: the point-to-point step and its covariance (Censi 2007).
#include "robicp/minimizers/point_to_point_with_cov.hpp"

#include "censi_covariance.hpp"

namespace robicp {

PointToPointWithCovErrorMinimizer::PointToPointWithCovErrorMinimizer(double degeneracy_threshold, double sensor_std_dev)
    : rigid_(degeneracy_threshold), std_dev_(sensor_std_dev) {}

ModuleSpec PointToPointWithCovErrorMinimizer::spec() {
  return with_covariance(PointToPointErrorMinimizer::spec(), "PointToPointWithCovErrorMinimizer");
}

std::unique_ptr<ErrorMinimizer> PointToPointWithCovErrorMinimizer::create(const Params& p) {
  return std::make_unique<PointToPointWithCovErrorMinimizer>(p.get_double("degeneracyThreshold"),
                                                             p.get_double("sensorStdDev"));
}

std::optional<Matrix6d> PointToPointWithCovErrorMinimizer::covariance(const MatchedPairs& pairs,
                                                                      const MinimizerResult& step) const {
  return point_to_point_covariance(pairs, step.delta, std_dev_);
}

}  // namespace robicp
