#pragma once
// TrackedKnn's skip test, written once for one query (float) and for four at a time (Float4, SSE lanes): whether
// the tracked neighbours are still the answer after the query moved. Both forms run the same float operations in
// the same order, so a query gets the same verdict and bound in either. Float4 needs SSE: without it (or with
// ROBICP_PORTABLE_SEARCH) TrackedKnn tests one query at a time.
#if defined(__SSE2__) && !defined(ROBICP_PORTABLE_SEARCH)
#define ROBICP_TRACKING_SSE 1
#include <xmmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>

namespace robicp::detail {

#if defined(ROBICP_TRACKING_SSE)
struct Float4 {
  __m128 v;
  Float4() = default;
  Float4(__m128 x) : v(x) {}  // NOLINT: a lane vector is its register
  explicit Float4(float x) : v(_mm_set1_ps(x)) {}
  Float4 operator+(Float4 o) const { return _mm_add_ps(v, o.v); }
  Float4 operator-(Float4 o) const { return _mm_sub_ps(v, o.v); }
  Float4 operator*(Float4 o) const { return _mm_mul_ps(v, o.v); }
  Float4 operator>(Float4 o) const { return _mm_cmpgt_ps(v, o.v); }  // lane masks
  Float4 operator<=(Float4 o) const { return _mm_cmple_ps(v, o.v); }
  Float4 operator|(Float4 o) const { return _mm_or_ps(v, o.v); }
  Float4 operator&(Float4 o) const { return _mm_and_ps(v, o.v); }
};
// std::min(a, b) is _mm_min_ps(b, a) and std::max(a, b) is _mm_max_ps(b, a), NaN included.
inline Float4 min_of(Float4 a, Float4 b) { return _mm_min_ps(b.v, a.v); }
inline Float4 max_of(Float4 a, Float4 b) { return _mm_max_ps(b.v, a.v); }
inline Float4 sqrt_of(Float4 a) { return _mm_sqrt_ps(a.v); }
#endif
inline float min_of(float a, float b) { return std::min(a, b); }
inline float max_of(float a, float b) { return std::max(a, b); }
inline float sqrt_of(float a) { return std::sqrt(a); }

// Squared distance as the tree's leaf scan computes it: (dx^2 + dy^2) + dz^2.
template <class F>
F scan_distance2(F dx, F dy, F dz) {
  return dx * dx + dy * dy + dz * dz;
}
// Length as Eigen's norm() computes it: sqrt(dx^2 + (dy^2 + dz^2)).
template <class F>
F eigen_norm(F dx, F dy, F dz) {
  return sqrt_of(dx * dx + (dy * dy + dz * dz));
}
// KdTree::bound_covering.
template <class F>
F bound_covering_of(F d2) {
  return d2 * F(1 + 1e-5f) + F(std::numeric_limits<float>::min());
}

// The skip test. Every point outside the tracked set is at least outsider_min from the query now (triangle
// inequality: it was at least the last member's distance from the anchor, and the query moved since). The
// members are the answer if no outsider can be within max_dist, or if `have_k` members are found, the k-th at
// kth <= max_dist, and no outsider can be as close. The margin covers float rounding: a tie is never resolved.
template <class F, class Mask>
Mask members_are_nearest(F kth, F outsider_min, F max_dist, Mask have_k) {
  const F margin = F(1e-5f) * (F(1.f) + kth);
  return (outsider_min > max_dist + margin) | (have_k & (kth <= max_dist) & (outsider_min > kth + margin));
}

// k = 3 with a full tracked set of 4 (the paper's matcher), from the members' new squared distances d (tracked
// order): the test needs only the largest (for the bound) and the second largest (the 3rd nearest), taken without
// sorting. Most queries of an ICP iteration fail it and go to the tree with `bound`, which the 4 members are
// within; only those that pass sort their members.
template <class F, class Mask>
Mask three_of_four_are_nearest(const F* d, F outsider_min, F max_dist, Mask all, F& bound) {
  const F hi01 = max_of(d[0], d[1]), lo01 = min_of(d[0], d[1]);
  const F hi23 = max_of(d[2], d[3]), lo23 = min_of(d[2], d[3]);
  bound = bound_covering_of(max_of(hi01, hi23));
  const F kth = sqrt_of(max_of(min_of(hi01, hi23), max_of(lo01, lo23)));
  return members_are_nearest(kth, outsider_min, max_dist, all);
}

}  // namespace robicp::detail
