#pragma once
// Helper of the subsampling filters: keep the points passing a test, with their normals and descriptors.
#include <algorithm>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp {

// Keeps, in order, the points i for which keep(i) is true (PointCloud::select keeps everything aligned).
template <class Pred>
void keep_if(PointCloud& cloud, Pred keep) {
  std::vector<Index> ids;
  ids.reserve(static_cast<size_t>(cloud.size()));
  for (Index i = 0; i < cloud.size(); ++i)
    if (keep(i)) ids.push_back(i);
  if (static_cast<Index>(ids.size()) != cloud.size()) cloud.select(ids);
}

// Keeps the points listed in `ids` (distinct, in any order) in the cloud's order.
inline void keep_ids(PointCloud& cloud, std::vector<Index> ids) {
  std::sort(ids.begin(), ids.end());
  cloud.select(ids);
}

}  // namespace robicp
