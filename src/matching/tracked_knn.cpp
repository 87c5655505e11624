#include "robicp/matching/tracked_knn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace robicp {

namespace {
constexpr int kMaxTracked = 65;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kReach = 1.25f;  // search radius / max_dist

// Squared distances from q to 4 tracked members (xyz: 4 x, 4 y, 4 z), as the tree's scan computes them.
void four_distances(const float* q, const float* xyz, float* d) {
  for (int j = 0; j < 4; ++j) {
    const float dx = xyz[j] - q[0], dy = xyz[4 + j] - q[1], dz = xyz[8 + j] - q[2];
    d[j] = dx * dx + dy * dy + dz * dz;
  }
}

// kk = 4 (the paper's k = 3): a 5-comparator sorting network on keys (distance bits, member index), which
// orders as a stable insertion sort does, without its data-dependent branches. Invalid members sort last.
int sorted_four(const float* d, const int* t_ids, int* ids, float* d2) {
  std::uint64_t key[4];
  int members = 0;
  for (int j = 0; j < 4; ++j) {
    std::uint32_t bits;  // distances are >= +0: their bit patterns are in their order
    std::memcpy(&bits, &d[j], sizeof bits);
    const bool valid = t_ids[j] >= 0;
    members += valid;
    key[j] = (valid ? std::uint64_t{bits} : std::uint64_t{0xffffffffu}) << 2 | static_cast<std::uint64_t>(j);
  }
  auto order = [&key](int a, int b) {
    const std::uint64_t lo = std::min(key[a], key[b]), hi = std::max(key[a], key[b]);
    key[a] = lo;
    key[b] = hi;
  };
  order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
  for (int j = 0; j < 4; ++j) {
    const int m = static_cast<int>(key[j] & 3);
    ids[j] = t_ids[m];
    d2[j] = d[m];
  }
  return members;
}
#if defined(__SSE2__)
// Columns c, c + 1, c + 2, c + 3 of a 3 x N column-major float matrix (12 floats from p) as x, y, z lanes.
void columns4(const float* p, __m128& x, __m128& y, __m128& z) {
  const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4), c = _mm_loadu_ps(p + 8);  // x0y0z0x1 y1z1x2y2 z2x3y3z3
  x = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 2, 3, 0)), _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2)),
                     _MM_SHUFFLE(2, 0, 1, 0));
  y = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)), _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)),
                     _MM_SHUFFLE(2, 0, 2, 0));
  z = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)), _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)),
                     _MM_SHUFFLE(2, 0, 2, 0));
}

// (a * a + b * b) + c * c lane by lane (four_distances' order), and a * a + (b * b + c * c) (Eigen's squaredNorm).
__m128 sum_squares(__m128 a, __m128 b, __m128 c) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(a, a), _mm_mul_ps(b, b)), _mm_mul_ps(c, c));
}
__m128 eigen_squared_norm(__m128 a, __m128 b, __m128 c) {
  return _mm_add_ps(_mm_mul_ps(a, a), _mm_add_ps(_mm_mul_ps(b, b), _mm_mul_ps(c, c)));
}
#endif
}  // namespace

std::vector<Index> spatial_order(const Matrix3Xf& pts) {
  const Index n = pts.cols();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(kInf), hi = -lo;
  for (Index i = 0; i < n; ++i)
    if (pts.col(i).allFinite()) {
      lo = lo.cwiseMin(pts.col(i));
      hi = hi.cwiseMax(pts.col(i));
    }
  const float cell = std::max((hi - lo).maxCoeff() / 1023.f, 1e-6f);
  auto spread = [](std::uint64_t v) {  // bits of v, two zeros between each
    std::uint64_t x = v & 0x3ff;
    x = (x | (x << 16)) & 0x30000ff;
    x = (x | (x << 8)) & 0x300f00f;
    x = (x | (x << 4)) & 0x30c30c3;
    return (x | (x << 2)) & 0x9249249;
  };
  std::vector<std::pair<std::uint64_t, Index>> keyed(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) {
    std::uint64_t key = 0;
    if (pts.col(i).allFinite())
      for (int d = 0; d < 3; ++d)
        key |= spread(static_cast<std::uint64_t>(std::clamp((pts(d, i) - lo[d]) / cell, 0.f, 1023.f))) << d;
    keyed[static_cast<size_t>(i)] = {key, i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Index> order(static_cast<size_t>(n));
  for (size_t j = 0; j < keyed.size(); ++j) order[j] = keyed[j].second;
  return order;
}

TrackedKnn::TrackedKnn(const KdTree& tree, int k, float max_dist, int extra)
    : tree_(tree),
      k_(std::clamp(k, 1, kMaxTracked - 1)),
      kk_(std::min(k_ + std::max(extra, 1), kMaxTracked)),
      max_dist_(max_dist) {}

void TrackedKnn::update(const Matrix3Xf& queries) {
  const Index n = queries.cols();
  const bool first = anchors_.cols() != n;
  if (first) {
    anchors_ = queries;
    tracked_ids_.assign(static_cast<size_t>(n * kk_), -1);
    tracked_d_.assign(static_cast<size_t>(n * kk_), kInf);
    tracked_xyz_.assign(static_cast<size_t>(n * 3 * kk_), kInf);
    ids_.assign(static_cast<size_t>(n * k_), -1);
    dists2_.assign(static_cast<size_t>(n * k_), kInf);
  }
  searched_ = 0;
  // The searched ones go to the tree kPacket at a time, in spatial order.
  const float reach = max_dist_ * kReach;
  Index pending[KdTree::kPacket];
  float bounds[KdTree::kPacket];
  int count = 0;
  Index last = -1;  // the last query searched (its answer is known)
  Index block = 0;  // the paper's k = 3: queries [block - 4, block) tested at once, their verdicts in three
  Three4 three;
  for (Index i = 0; i < n; ++i) {
    const float* q = queries.col(i).data();
    float bound = kInf;  // squared distance that the tracked set's members are all within, now
    if (first) {
      // No tracked set yet: the last searched query is a neighbour (spatial order) and its kk distinct
      // answers bound this one's kk-th distance.
      if (last >= 0) bound = tree_.bound_of(q, tracked_ids_.data() + last * kk_, kk_);
    } else {
      if (i >= block && i + 4 <= n && k_ == 3 && kk_ == 4) {
        test_three4(queries, i, three);
        block = i + 4;
      }
      const int lane = static_cast<int>(i - (block - 4));
      if (i < block && (three.full >> lane & 1u) != 0) {  // reuse's test done: its verdict, or what follows it
        if ((three.fails >> lane & 1u) != 0) {
          bound = three.bound[lane];
        } else {
          int ids[4];
          float d2[4];
          const int members = sorted_four(three.d[lane], tracked_ids_.data() + i * 4, ids, d2);
          if (accept(i, ids, d2, members, three.outsider_min[lane], bound)) continue;
        }
      } else if (reuse(q, i, bound)) {
        continue;
      }
    }
    pending[count] = i;
    // The members' new distances bound the kk-th neighbour (kk distinct points are within), so the search
    // prunes from the first node. Searched a guard band beyond max_dist, so a query with no neighbour in
    // range still learns how far the nearest outsider is and can skip the tree while it moves less than that.
    bounds[count++] = std::min(reach * reach, bound);
    if (count == KdTree::kPacket) {
      last = pending[count - 1];
      search(queries, pending, bounds, count);
    }
  }
  search(queries, pending, bounds, count);
}

void TrackedKnn::search(const Matrix3Xf& queries, const Index* which, const float* bounds, int& count) {
  const float* q[KdTree::kPacket];
  int* t_ids[KdTree::kPacket];
  float* t_d[KdTree::kPacket];
  float* t_xyz[KdTree::kPacket];
  for (int l = 0; l < count; ++l) {
    q[l] = queries.col(which[l]).data();
    t_ids[l] = tracked_ids_.data() + which[l] * kk_;
    t_d[l] = tracked_d_.data() + which[l] * kk_;
    t_xyz[l] = tracked_xyz_.data() + which[l] * 3 * kk_;
  }
  tree_.knn_packet(count, q, kk_, t_ids, t_d, bounds, t_xyz);
  const float in_range2 = max_dist_ * max_dist_;
  for (int l = 0; l < count; ++l) {
    const Index i = which[l];
    anchors_.col(i) = queries.col(i);
    for (int j = 0; j < k_; ++j) {
      const bool in_range = t_ids[l][j] >= 0 && t_d[l][j] <= in_range2;
      ids_[i * k_ + j] = in_range ? t_ids[l][j] : -1;
      dists2_[i * k_ + j] = in_range ? t_d[l][j] : kInf;
    }
    for (int j = 0; j < kk_; ++j) t_d[l][j] = std::sqrt(t_d[l][j]);
  }
  searched_ += count;
  count = 0;
}

// k = 3 with a full set of 4 (the paper's matcher), from the 4 new distances d: reuse's test needs only the
// largest and the third smallest, taken without sorting; most queries fail it (82-97 % of an ICP iteration's
// until the last few), and only those that pass sort their members. Sets `bound` as reuse does.
bool TrackedKnn::may_skip_three(const float* d, float outsider_min, float& bound) const {
  const float hi01 = std::max(d[0], d[1]), lo01 = std::min(d[0], d[1]);
  const float hi23 = std::max(d[2], d[3]), lo23 = std::min(d[2], d[3]);
  bound = KdTree::bound_covering(std::max(hi01, hi23));
  const float kth = std::sqrt(std::max(std::min(hi01, hi23), std::max(lo01, lo23)));  // the second largest
  const float margin = 1e-5f * (1.f + kth);
  return outsider_min > max_dist_ + margin || (kth <= max_dist_ && outsider_min > kth + margin);
}

// reuse's first test for k = 3 (four_distances, then may_skip_three) on queries i .. i + 3 at once, each in an
// SSE lane with the same float operations (the scalar test was 12 % of a study's time); see Three4.
void TrackedKnn::test_three4(const Matrix3Xf& queries, Index i, Three4& out) const {
  const int* ids = tracked_ids_.data() + i * 4;
  const float* td = tracked_d_.data() + i * 4;
#if defined(__SSE2__)
  __m128 qx, qy, qz, ax, ay, az;
  columns4(queries.col(i).data(), qx, qy, qz);
  columns4(anchors_.col(i).data(), ax, ay, az);
  const __m128 moved = _mm_sqrt_ps(eigen_squared_norm(_mm_sub_ps(qx, ax), _mm_sub_ps(qy, ay), _mm_sub_ps(qz, az)));
  // The members' coordinates, query by query (4 x, 4 y, 4 z), turned into member by member.
  const float* t = tracked_xyz_.data() + i * 12;
  __m128 x[4], y[4], z[4];
  for (int l = 0; l < 4; ++l)
    x[l] = _mm_loadu_ps(t + 12 * l), y[l] = _mm_loadu_ps(t + 12 * l + 4), z[l] = _mm_loadu_ps(t + 12 * l + 8);
  _MM_TRANSPOSE4_PS(x[0], x[1], x[2], x[3]);
  _MM_TRANSPOSE4_PS(y[0], y[1], y[2], y[3]);
  _MM_TRANSPOSE4_PS(z[0], z[1], z[2], z[3]);
  __m128 d[4];
  for (int j = 0; j < 4; ++j) d[j] = sum_squares(_mm_sub_ps(x[j], qx), _mm_sub_ps(y[j], qy), _mm_sub_ps(z[j], qz));
  // std::max(a, b) is _mm_max_ps(b, a) and std::min(a, b) is _mm_min_ps(b, a), NaN included.
  const __m128 hi01 = _mm_max_ps(d[1], d[0]), lo01 = _mm_min_ps(d[1], d[0]);
  const __m128 hi23 = _mm_max_ps(d[3], d[2]), lo23 = _mm_min_ps(d[3], d[2]);
  const __m128 far = _mm_max_ps(hi23, hi01);  // its KdTree::bound_covering, lane by lane:
  _mm_storeu_ps(out.bound, _mm_add_ps(_mm_mul_ps(far, _mm_set1_ps(1 + 1e-5f)), _mm_set1_ps(std::numeric_limits<float>::min())));
  const __m128 kth = _mm_sqrt_ps(_mm_max_ps(_mm_max_ps(lo23, lo01), _mm_min_ps(hi23, hi01)));
  const __m128 margin = _mm_mul_ps(_mm_set1_ps(1e-5f), _mm_add_ps(_mm_set1_ps(1.f), kth));
  const __m128 outsider_min = _mm_sub_ps(_mm_setr_ps(td[3], td[7], td[11], td[15]), moved);
  const __m128 max_dist = _mm_set1_ps(max_dist_);
  const __m128 skip = _mm_or_ps(_mm_cmpgt_ps(outsider_min, _mm_add_ps(max_dist, margin)),
                                _mm_and_ps(_mm_cmple_ps(kth, max_dist), _mm_cmpgt_ps(outsider_min, _mm_add_ps(kth, margin))));
  _mm_storeu_ps(out.outsider_min, outsider_min);
  _MM_TRANSPOSE4_PS(d[0], d[1], d[2], d[3]);  // back to query by query
  for (int l = 0; l < 4; ++l) _mm_storeu_ps(out.d[l], d[l]);
  out.full = unsigned{ids[3] >= 0} | unsigned{ids[7] >= 0} << 1 | unsigned{ids[11] >= 0} << 2 | unsigned{ids[15] >= 0} << 3;
  out.fails = out.full & ~static_cast<unsigned>(_mm_movemask_ps(skip));
#else
  out.full = out.fails = 0;
  for (int l = 0; l < 4; ++l) {
    if (ids[4 * l + 3] < 0) continue;
    out.full |= 1u << l;
    const float* q = queries.col(i + l).data();
    four_distances(q, tracked_xyz_.data() + (i + l) * 12, out.d[l]);
    out.outsider_min[l] = td[4 * l + 3] - (Eigen::Map<const Eigen::Vector3f>(q) - anchors_.col(i + l)).norm();
    if (!may_skip_three(out.d[l], out.outsider_min[l], out.bound[l])) out.fails |= 1u << l;
  }
#endif
}

// The members' new squared distances from q, closest first (equal ones in tracked order), into ids / d2;
// returns how many members there are (kk = 4 goes through sorted_four). Coordinates come from the tracked set.
int TrackedKnn::member_distances(const float* q, Index i, int* ids, float* d2) const {
  const int* t_ids = tracked_ids_.data() + i * kk_;
  const float* x = tracked_xyz_.data() + i * 3 * kk_;
  const float* y = x + kk_;
  const float* z = y + kk_;
  int members = 0;
  for (int j = 0; j < kk_; ++j) {
    if (t_ids[j] < 0) continue;
    const float dx = x[j] - q[0], dy = y[j] - q[1], dz = z[j] - q[2];
    const float dist = dx * dx + dy * dy + dz * dz;
    int pos = members++;
    for (; pos > 0 && d2[pos - 1] > dist; --pos) {
      ids[pos] = ids[pos - 1];
      d2[pos] = d2[pos - 1];
    }
    ids[pos] = t_ids[j];
    d2[pos] = dist;
  }
  return members;
}

// True (and the answer written: the members' new distances) if no outsider can have come closer.
bool TrackedKnn::reuse(const float* q, Index i, float& bound) {
  const Eigen::Map<const Eigen::Vector3f> p(q);
  const float moved = (p - anchors_.col(i)).norm();
  const int* t_ids = tracked_ids_.data() + i * kk_;
  const float* t_d = tracked_d_.data() + i * kk_;
  // Outsiders were at least as far from the anchor as the last tracked neighbour (or the search reach if
  // the set is not full), so now at least d_out - moved from the query.
  const float d_out = t_ids[kk_ - 1] >= 0 ? t_d[kk_ - 1] : max_dist_ * kReach;
  const float outsider_min = d_out - moved;

  int ids[kMaxTracked];
  float d2[kMaxTracked];
  int members;
  if (kk_ == 4) {  // the paper's k = 3: four distances, computed once
    float d[4];
    four_distances(q, tracked_xyz_.data() + i * 12, d);
    if (k_ == 3 && t_ids[3] >= 0 && !may_skip_three(d, outsider_min, bound)) return false;
    members = sorted_four(d, t_ids, ids, d2);
  } else {
    members = member_distances(q, i, ids, d2);
  }
  return accept(i, ids, d2, members, outsider_min, bound);
}

// reuse's verdict from the members' new distances (ids / d2, closest first): true, and the answer written, if no
// outsider can have come closer.
bool TrackedKnn::accept(Index i, const int* ids, const float* d2, int members, float outsider_min, float& bound) {
  // The kk members (distinct: one search's answer) bound the kk-th neighbour.
  if (members == kk_) bound = KdTree::bound_covering(d2[kk_ - 1]);
  const int have = std::min(members, k_);
  const float kth = have > 0 ? std::sqrt(d2[have - 1]) : 0.f;
  // Float rounding margin: never claim a tie is resolved.
  const float margin = 1e-5f * (1.f + kth);
  const bool outsiders_out_of_range = outsider_min > max_dist_ + margin;
  const bool members_win = have == k_ && kth <= max_dist_ && outsider_min > kth + margin;
  if (!outsiders_out_of_range && !members_win) return false;

  int* out_ids = ids_.data() + i * k_;
  float* out_d2 = dists2_.data() + i * k_;
  const float max_d2 = max_dist_ * max_dist_;
  for (int j = 0; j < k_; ++j) {
    const bool in_range = j < have && d2[j] <= max_d2;
    out_ids[j] = in_range ? ids[j] : -1;
    out_d2[j] = in_range ? d2[j] : kInf;
  }
  return true;
}

}  // namespace robicp
