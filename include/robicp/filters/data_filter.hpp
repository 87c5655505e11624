#pragma once
// Stage 1: data-point filters. Each one transforms a cloud in place (subsample, add normals, ...).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/registry.hpp"
#include "robicp/util/random.hpp"

namespace robicp {

class DataFilter {
 public:
  virtual ~DataFilter() = default;
  virtual std::string name() const = 0;
  // Random filters draw from `rng` only, so a chain run from one seed is deterministic.
  virtual void apply(PointCloud& cloud, Rng& rng) const = 0;
  // Memory the filter allocates on a cloud of `points` points, beyond the cloud itself (a rough upper
  // bound, checked before it runs so that a huge cloud gets a clear error, not an allocator abort).
  virtual std::uint64_t working_bytes(Index points) const { return 64 * static_cast<std::uint64_t>(points); }
  // Applies this filter and then `next` in one pass, with the result of apply then next.apply, where the pair
  // allows a shortcut (SurfaceNormal then MaxDensity: no normal for a point that is dropped); false otherwise.
  virtual bool apply_fused(const DataFilter& /*next*/, PointCloud& /*cloud*/, Rng& /*rng*/) const { return false; }
};

using DataFilterChain = std::vector<std::shared_ptr<const DataFilter>>;

// Applies the filters in order, fusing neighbours where they can be; each checks first that its working memory
// is available for the cloud as it is when its turn comes.
void apply_filters(const DataFilterChain& filters, PointCloud& cloud, Rng& rng);

// Adds every data filter module (SurfaceNormalDataPointsFilter, ...) to the registry.
void register_data_filters(Registry<DataFilter>& registry);

}  // namespace robicp
