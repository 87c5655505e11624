// DifferentialTransformationChecker: convergence on the smoothed per-iteration motion (libpointmatcher).
#include "robicp/checkers/differential_checker.hpp"

#include <cstdio>

#include "robicp/checkers/motion.hpp"

namespace robicp {

ModuleSpec DifferentialTransformationChecker::spec() {
  return {"DifferentialTransformationChecker",
          "Converged when the mean rotation and translation change over the last iterations fall below thresholds",
          {double_param("minDiffRotErr", 0.001, "Threshold on the mean rotation change (rad)", 0, 6.2831854),
           double_param("minDiffTransErr", 0.001, "Threshold on the mean translation change (m)", 0),
           int_param("smoothLength", 3, "Number of iterations over which the changes are averaged", 1, 2147483647)}};
}

std::unique_ptr<TransformationChecker> DifferentialTransformationChecker::create(const Params& p) {
  return std::make_unique<DifferentialTransformationChecker>(
      p.get_double("minDiffRotErr"), p.get_double("minDiffTransErr"), p.get_int("smoothLength"));
}

CheckStatus DifferentialTransformationChecker::check(const Eigen::Isometry3d& previous,
                                                     const Eigen::Isometry3d& current, CheckerState& state) const {
  if (!all_finite(previous, current)) {
    state.message = "the estimate is not finite";
    return CheckStatus::Failed;
  }
  // Translations of the motion since the start, T T0^-1, as libpointmatcher's loop sees them (it moves the reading by
  // the initial estimate first); the rotation change is the same either way.
  const Eigen::Isometry3d start_inverse = state.initial.inverse();
  state.deltas.push({rotation_change(previous, current),
                     translation_change(previous * start_inverse, current * start_inverse)},
                    smooth_);
  if (state.deltas.size() < smooth_) return CheckStatus::Continue;
  const Eigen::Vector2d mean = state.deltas.mean();
  if (!(mean.x() < min_rot_ && mean.y() < min_trans_)) return CheckStatus::Continue;
  char buf[200];
  std::snprintf(buf, sizeof buf, "mean change over the last %ld iterations %.3g rad < %.3g and %.3g m < %.3g", smooth_,
                mean.x(), min_rot_, mean.y(), min_trans_);
  state.message = buf;
  return CheckStatus::Converged;
}

void DifferentialTransformationChecker::restart(CheckerState& state) const { state.deltas.clear(); }

}  // namespace robicp
