// BoundTransformationChecker: a registration that moves too far from its initial estimate has failed.
#include "robicp/checkers/bound_checker.hpp"

#include <cstdio>

#include "robicp/checkers/motion.hpp"

namespace robicp {

namespace {
std::string excess(const char* what, double value, const char* bound, double limit, const char* unit) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s %.4g %s from the initial estimate exceeds %s = %.4g by %.4g %s", what, value, unit,
                bound, limit, value - limit, unit);
  return buf;
}
}  // namespace

ModuleSpec BoundTransformationChecker::spec() {
  return {"BoundTransformationChecker",
          "Fails the registration when the estimate moves beyond bounds from the initial estimate",
          {double_param("maxRotationNorm", 1, "Maximum rotation angle of the motion since the initial estimate (rad)", 0),
           double_param("maxTranslationNorm", 1, "Maximum translation norm of the motion since the initial estimate (m)", 0)}};
}

std::unique_ptr<TransformationChecker> BoundTransformationChecker::create(const Params& p) {
  return std::make_unique<BoundTransformationChecker>(p.get_double("maxRotationNorm"),
                                                      p.get_double("maxTranslationNorm"));
}

CheckStatus BoundTransformationChecker::check(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current,
                                              CheckerState& state) const {
  if (!all_finite(previous, current)) {
    state.message = "the estimate is not finite";
    return CheckStatus::Failed;
  }
  const double rot = rotation_change(state.initial, current);
  // The motion since the start, as libpointmatcher bounds it (its T_iter: the reading already moved by the start).
  const double trans = (current * state.initial.inverse()).translation().norm();
  std::string msg;
  if (rot > max_rot_) msg = excess("rotation", rot, "maxRotationNorm", max_rot_, "rad");
  if (trans > max_trans_)
    msg += (msg.empty() ? "" : "; ") + excess("translation", trans, "maxTranslationNorm", max_trans_, "m");
  if (msg.empty()) return CheckStatus::Continue;
  state.message = msg;
  return CheckStatus::Failed;
}

}  // namespace robicp
