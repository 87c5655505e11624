#include "robicp/filters/random_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "keep_if.hpp"
#include "random_subset.hpp"

namespace robicp {

RandomSamplingFilter::RandomSamplingFilter(double prob, SamplingMethod method) : prob_(prob), method_(method) {}

std::vector<Index> random_subset(Index n, Index m, Rng& rng) {
  m = std::min(n, m);
  std::vector<Index> ids(static_cast<size_t>(n));
  std::iota(ids.begin(), ids.end(), Index{0});
  for (Index i = 0; i < m; ++i) {
    const Index j = i + std::min(n - i - 1, static_cast<Index>(rng.uniform() * static_cast<double>(n - i)));
    std::swap(ids[static_cast<size_t>(i)], ids[static_cast<size_t>(j)]);
  }
  ids.resize(static_cast<size_t>(m));
  std::sort(ids.begin(), ids.end());
  return ids;
}

void RandomSamplingFilter::apply(PointCloud& cloud, Rng& rng) const {
  if (method_ == SamplingMethod::ExactCount) {
    const Index n = cloud.size();  // round(prob * N) points
    cloud.select(random_subset(n, static_cast<Index>(std::llround(prob_ * static_cast<double>(n))), rng));
    return;
  }
  // libpointmatcher's method 0 (one draw per point); its cap of floor(prob N) + 1 points is left out, as it
  // biases the sample towards the start of the cloud.
  keep_if(cloud, [&](Index) { return rng.uniform() < prob_; });
}

ModuleSpec RandomSamplingFilter::spec() {
  return {"RandomSamplingDataPointsFilter",
          "Subsampling: keeps each point with probability prob",
          {double_param("prob", 0.75, "probability of keeping a point", 0, 1),
           int_param("randomSamplingMethod", 0, "0: one draw per point; 1: exactly round(prob N) points", 0, 1)}};
}

std::unique_ptr<DataFilter> RandomSamplingFilter::create(const Params& p) {
  return std::make_unique<RandomSamplingFilter>(p.get_double("prob"),
                                                static_cast<SamplingMethod>(p.get_int("randomSamplingMethod")));
}

}  // namespace robicp
