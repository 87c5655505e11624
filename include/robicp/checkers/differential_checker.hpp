#pragma once
// DifferentialTransformationChecker: converged when the last iterations barely moved (libpointmatcher).
#include <memory>

#include "robicp/checkers/transformation_checker.hpp"

namespace robicp {

class DifferentialTransformationChecker : public TransformationChecker {
 public:
  DifferentialTransformationChecker(double min_rot, double min_trans, long smooth_length)
      : min_rot_(min_rot), min_trans_(min_trans), smooth_(smooth_length) {}
  static ModuleSpec spec();
  static std::unique_ptr<TransformationChecker> create(const Params& params);

  std::string name() const override { return "DifferentialTransformationChecker"; }
  // Pushes (angle of previous^-1 current, the change of the translation of the motion since the start,
  // T state.initial^-1, as libpointmatcher measures it) into state.deltas, a window of the last smoothLength;
  // Converged once it is full and its means are both strictly below minDiffRotErr and minDiffTransErr.
  CheckStatus check(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current,
                    CheckerState& state) const override;
  // Empties the window: smoothLength more iterations before it can converge.
  void restart(CheckerState& state) const override;

 private:
  double min_rot_, min_trans_;
  long smooth_;
};

}  // namespace robicp
