#pragma once
// FixStepSamplingDataPointsFilter: keeps one point every `startStep`, from a random phase in [0, startStep).
#include "robicp/filters/data_filter.hpp"

namespace robicp {

class FixStepSamplingFilter : public DataFilter {
 public:
  explicit FixStepSamplingFilter(int start_step = 10, int end_step = 10, double step_mult = 1);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "FixStepSamplingDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override { return 8 * static_cast<std::uint64_t>(points); }

 private:
  int start_step_, end_step_;
  double step_mult_;
};

}  // namespace robicp
