// ErrorChangeTransformationChecker: convergence on the change of the matches' statistics (Open3D).
#include "robicp/checkers/error_change_checker.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "robicp/checkers/motion.hpp"

namespace robicp {

ModuleSpec ErrorChangeTransformationChecker::spec() {
  return {"ErrorChangeTransformationChecker",
          "Converged when the matched fraction of the reading and the RMS distance of the matches stop changing "
          "(Open3D's relative_fitness and relative_rmse)",
          {double_param("maxFitnessChange", 1e-6, "Threshold on the change of matches / (reading points x knn)", 0, 1),
           double_param("maxRmseChange", 1e-6, "Threshold on the change of the matches' RMS point-to-point distance (m)",
                        0)}};
}

std::unique_ptr<TransformationChecker> ErrorChangeTransformationChecker::create(const Params& p) {
  return std::make_unique<ErrorChangeTransformationChecker>(p.get_double("maxFitnessChange"),
                                                            p.get_double("maxRmseChange"));
}

CheckStatus ErrorChangeTransformationChecker::check(const Eigen::Isometry3d& previous,
                                                    const Eigen::Isometry3d& current, CheckerState& state) const {
  if (!all_finite(previous, current)) {
    state.message = "the estimate is not finite";
    return CheckStatus::Failed;
  }
  const Eigen::Vector2d now(state.fitness, state.rmse);
  const Eigen::Vector2d change = (now - state.last_statistics).cwiseAbs();  // NaN on the first iteration
  state.last_statistics = now;
  if (!(change.x() < max_fitness_ && change.y() < max_rmse_)) return CheckStatus::Continue;
  char buf[200];
  std::snprintf(buf, sizeof buf, "change of the matched fraction %.3g < %.3g and of the RMS distance %.3g m < %.3g",
                change.x(), max_fitness_, change.y(), max_rmse_);
  state.message = buf;
  return CheckStatus::Converged;
}

void ErrorChangeTransformationChecker::restart(CheckerState& state) const {
  state.last_statistics.setConstant(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace robicp
