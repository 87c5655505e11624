#pragma once
// Stage 1: data-point filters. Each one transforms a cloud in place (subsample, add normals, ...).
#include <cstdint>
#include <string>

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
};

// Adds every data filter module (SurfaceNormalDataPointsFilter, ...) to the registry.
void register_data_filters(Registry<DataFilter>& registry);

}  // namespace robicp
