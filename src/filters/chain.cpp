#include <string>

#include "robicp/filters/data_filter.hpp"
#include "robicp/util/memory.hpp"

namespace robicp {

namespace {
void require_working_memory(const DataFilter& f, const PointCloud& cloud) {
  require_memory(f.working_bytes(cloud.size()), f.name() + " on " + std::to_string(cloud.size()) + " points",
                 kSubsampleAdvice);
}
}  // namespace

void apply_filters(const DataFilterChain& filters, PointCloud& cloud, Rng& rng) {
  for (size_t i = 0; i < filters.size(); ++i) {
    const DataFilter& f = *filters[i];
    require_working_memory(f, cloud);
    if (i + 1 < filters.size() && f.apply_fused(*filters[i + 1], cloud, rng)) {  // within the first's memory
      ++i;
      continue;
    }
    f.apply(cloud, rng);
  }
}

}  // namespace robicp
