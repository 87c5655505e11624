#pragma once
// RandomSamplingDataPointsFilter: keeps a random fraction `prob` of the points, in their original order.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

enum class SamplingMethod {
  Bernoulli = 0,  // each point kept independently with probability prob (libpointmatcher's method 0)
  ExactCount = 1  // exactly round(prob * N) points, uniformly chosen
};

class RandomSamplingFilter : public DataFilter {
 public:
  explicit RandomSamplingFilter(double prob = 0.75, SamplingMethod method = SamplingMethod::Bernoulli);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "RandomSamplingDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  double prob_;
  SamplingMethod method_;
};

}  // namespace robicp
