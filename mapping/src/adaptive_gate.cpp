#include "robicp/mapping/adaptive_gate.hpp"

#include <cmath>

#include "robicp/error.hpp"

namespace robicp::mapping {

AdaptiveGate::AdaptiveGate(GateOptions options) : options_(options) {
  if (!(options_.initial > 0) || !(options_.max_range > 0) || !(options_.sigmas > 0) || !(options_.min_motion >= 0))
    throw Error("adaptive gate: initial, max_range and sigmas must be > 0, min_motion >= 0");
}

double correction_displacement(const Eigen::Isometry3d& correction, double max_range) {
  const double theta = Eigen::AngleAxisd(correction.linear()).angle();
  return correction.translation().norm() + 2 * max_range * std::sin(theta / 2);
}

void AdaptiveGate::update(const Eigen::Isometry3d& prior, const Eigen::Isometry3d& registered) {
  const double d = correction_displacement(prior.inverse() * registered, options_.max_range);
  if (!(d > options_.min_motion)) return;
  sum_squares_ += d * d;
  ++samples_;
}

double AdaptiveGate::sigma() const {
  if (samples_ == 0) return options_.initial / options_.sigmas;
  return std::sqrt(sum_squares_ / static_cast<double>(samples_));
}

}  // namespace robicp::mapping
