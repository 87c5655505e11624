#pragma once
// ErrorChangeTransformationChecker: converged when the matches stop changing (Open3D's ICP criteria).
#include <memory>

#include "robicp/checkers/transformation_checker.hpp"

namespace robicp {

// Open3D's ICPConvergenceCriteria (relative_fitness, relative_rmse; despite the names, absolute changes):
// converged once both the matched fraction of the reading and the RMS point-to-point distance of the
// matches changed by less than the thresholds since the previous iteration. It looks at the matches each
// iteration minimised, so it stops one iteration after Open3D would, with that one more step taken.
class ErrorChangeTransformationChecker : public TransformationChecker {
 public:
  ErrorChangeTransformationChecker(double max_fitness_change, double max_rmse_change)
      : max_fitness_(max_fitness_change), max_rmse_(max_rmse_change) {}
  static ModuleSpec spec();
  static std::unique_ptr<TransformationChecker> create(const Params& params);

  std::string name() const override { return "ErrorChangeTransformationChecker"; }
  // Converged when (state.fitness, state.rmse) differ from the previous iteration's (kept in
  // state.last_statistics) by less than maxFitnessChange and maxRmseChange.
  CheckStatus check(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current,
                    CheckerState& state) const override;
  // Forgets the previous iteration's statistics: the next check only records its own.
  void restart(CheckerState& state) const override;
  bool uses_match_statistics() const override { return true; }

 private:
  double max_fitness_, max_rmse_;
};

}  // namespace robicp
