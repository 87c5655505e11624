#include "robicp/filters/fix_step_sampling.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

namespace robicp {

FixStepSamplingFilter::FixStepSamplingFilter(int start_step, int end_step, double step_mult)
    : start_step_(std::max(1, start_step)), end_step_(end_step), step_mult_(step_mult) {}

// libpointmatcher multiplies its step by stepMult (bounded by endStep) after each application, over the filter's
// lifetime. robicp's filters are immutable and shared between registrations, so every application uses startStep,
// as libpointmatcher's first does (a data filter runs once per cloud before the ICP loop).
void FixStepSamplingFilter::apply(PointCloud& cloud, Rng& rng) const {
  const Index step = start_step_;
  const Index phase = std::min(step - 1, static_cast<Index>(rng.uniform() * static_cast<double>(step)));
  std::vector<Index> keep;
  keep.reserve(static_cast<size_t>(cloud.size() / step + 1));
  for (Index i = phase; i < cloud.size(); i += step) keep.push_back(i);
  if (static_cast<Index>(keep.size()) != cloud.size()) cloud.select(keep);
}

ModuleSpec FixStepSamplingFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {
      "FixStepSamplingDataPointsFilter",
      "Subsampling: keeps one point every startStep, from a random first one",
      {int_param("startStep", 10, "keep one point in startStep (the step used here)", 1, 2147483647),
       int_param("endStep", 10, "final step of libpointmatcher's step schedule (accepted, unused)", 1, 2147483647),
       double_param("stepMult", 1, "factor of libpointmatcher's step schedule (accepted, unused)", 0.0000001, inf)}};
}

std::unique_ptr<DataFilter> FixStepSamplingFilter::create(const Params& p) {
  return std::make_unique<FixStepSamplingFilter>(static_cast<int>(p.get_int("startStep")),
                                                 static_cast<int>(p.get_int("endStep")), p.get_double("stepMult"));
}

}  // namespace robicp
