#include "robicp/filters/max_point_count.hpp"

#include <memory>

#include "random_subset.hpp"

namespace robicp {

MaxPointCountFilter::MaxPointCountFilter(Index max_count, std::uint64_t seed) : max_count_(max_count), seed_(seed) {}

// libpointmatcher reseeds a private generator with `seed` at every call, so a cloud always gives the same sample
// whatever ran before. Here the draws come from the chain's Rng (deterministic per registration seed) with `seed`
// mixed in, so two seeds still give two samples. The kept points stay in cloud order (libpointmatcher's come in
// the order of its swaps, and its last point is almost never drawn).
void MaxPointCountFilter::apply(PointCloud& cloud, Rng& rng) const {
  if (cloud.size() <= max_count_) return;
  Rng draws(derive_seed(rng.next(), seed_));
  cloud.select(random_subset(cloud.size(), max_count_, draws));
}

ModuleSpec MaxPointCountFilter::spec() {
  return {"MaxPointCountDataPointsFilter",
          "Subsampling: a cloud of more than maxCount points keeps maxCount of them, drawn uniformly",
          {int_param("seed", 1, "mixed into the random draws (each seed gives its own sample)", 0, 2147483647),
           int_param("maxCount", 1000, "maximum number of points", 0, 2147483647)}};
}

std::unique_ptr<DataFilter> MaxPointCountFilter::create(const Params& p) {
  return std::make_unique<MaxPointCountFilter>(static_cast<Index>(p.get_int("maxCount")),
                                               static_cast<std::uint64_t>(p.get_int("seed")));
}

}  // namespace robicp
