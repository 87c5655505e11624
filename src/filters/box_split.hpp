#pragma once
// Recursive median split of a cloud into boxes of at most `max_points` points, each cut across the longest
// side of its box at the median point along it (libpointmatcher's Elipsoids and SamplingSurfaceNormal filters).
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp {

// A point and its column in the cloud, moved around by the split (contiguous, so the partitions stay in cache).
struct BoxItem {
  Eigen::Vector3f p;
  int id;
};

// The cloud's points as items, in column order; without the non-finite ones if `finite_only`.
inline std::vector<BoxItem> box_items(const Matrix3Xf& pts, bool finite_only) {
  std::vector<BoxItem> items;
  items.reserve(static_cast<size_t>(pts.cols()));
  for (Index i = 0; i < pts.cols(); ++i)
    if (!finite_only || pts.col(i).allFinite()) items.push_back({pts.col(i), static_cast<int>(i)});
  return items;
}

namespace detail {
// libpointmatcher's argMax: the first axis of largest positive extent, x if none.
inline int longest_side(const Eigen::Vector3f& extent) {
  int best = 0;
  float len = 0;
  for (int d = 0; d < 3; ++d)
    if (extent[d] > len) len = extent[d], best = d;
  return best;
}

// Ties on the coordinate are broken by the column, so the boxes do not depend on the standard library's
// nth_element.
template <class Visit>
void split_range(std::vector<BoxItem>& items, int first, int last, Eigen::Vector3f lo, Eigen::Vector3f hi,
                 int max_points, Visit& visit) {
  const int count = last - first;
  if (count <= max_points) {
    visit(first, last);
    return;
  }
  const int dim = longest_side(hi - lo);
  const int mid = first + (count - count / 2);  // the left half takes the odd point
  std::nth_element(items.begin() + first, items.begin() + mid, items.begin() + last,
                   [dim](const BoxItem& a, const BoxItem& b) {
                     return a.p[dim] < b.p[dim] || (a.p[dim] == b.p[dim] && a.id < b.id);
                   });
  const float cut = items[static_cast<size_t>(mid)].p[dim];
  Eigen::Vector3f left_hi = hi, right_lo = lo;
  left_hi[dim] = cut;
  right_lo[dim] = cut;
  split_range(items, first, mid, lo, left_hi, max_points, visit);
  split_range(items, mid, last, right_lo, hi, max_points, visit);
}
}  // namespace detail

// Reorders `items` into boxes and calls visit(first, last) for every box, left before right; items[first, last)
// are the box's points. The box sides come from the cuts (the first box is the items' bounding box), so a cut
// follows the box's shape, not the spread of the points left in it.
template <class Visit>
void split_boxes(std::vector<BoxItem>& items, int max_points, Visit visit) {
  if (items.empty()) return;
  Eigen::Vector3f lo = items[0].p, hi = items[0].p;
  for (const BoxItem& it : items) lo = lo.cwiseMin(it.p), hi = hi.cwiseMax(it.p);
  detail::split_range(items, 0, static_cast<int>(items.size()), lo, hi, std::max(1, max_points), visit);
}

}  // namespace robicp
