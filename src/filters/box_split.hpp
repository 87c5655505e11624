#pragma once
// Recursive median split of a cloud into boxes of at most `max_points` points, each cut across the longest
// side of its box at the median point along it (libpointmatcher's Elipsoids and SamplingSurfaceNormal filters).
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp {

namespace detail {
// Index of the largest of the three extents (the first of equal ones; 0 if none is positive).
inline int longest_side(const Eigen::Vector3f& extent) {
  int best = 0;
  float len = 0;
  for (int d = 0; d < 3; ++d)
    if (extent[d] > len) len = extent[d], best = d;
  return best;
}

template <class Visit>
void split_range(const Matrix3Xf& pts, std::vector<int>& ids, int first, int last, Eigen::Vector3f lo,
                 Eigen::Vector3f hi, int max_points, Visit& visit) {
  const int count = last - first;
  if (count <= max_points) {
    visit(first, last);
    return;
  }
  const int dim = longest_side(hi - lo);
  const int mid = first + (count - count / 2);  // the left half takes the odd point
  std::nth_element(ids.begin() + first, ids.begin() + mid, ids.begin() + last,
                   [&](int a, int b) { return pts(dim, a) < pts(dim, b); });
  const float cut = pts(dim, ids[static_cast<size_t>(mid)]);
  Eigen::Vector3f left_hi = hi, right_lo = lo;
  left_hi[dim] = cut;
  right_lo[dim] = cut;
  split_range(pts, ids, first, mid, lo, left_hi, max_points, visit);
  split_range(pts, ids, mid, last, right_lo, hi, max_points, visit);
}
}  // namespace detail

// Calls visit(first, last) for every box, left before right; ids[first, last) are the box's points. `ids` is
// filled with 0..N-1 and reordered. The box sides come from the cuts (the first box is the cloud's bounding
// box), so a cut follows the box's shape, not the spread of the points left in it.
template <class Visit>
void split_boxes(const Matrix3Xf& pts, std::vector<int>& ids, int max_points, Visit visit) {
  ids.resize(static_cast<size_t>(pts.cols()));
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  if (ids.empty()) return;
  detail::split_range(pts, ids, 0, static_cast<int>(ids.size()), pts.rowwise().minCoeff(), pts.rowwise().maxCoeff(),
                      std::max(1, max_points), visit);
}

}  // namespace robicp
