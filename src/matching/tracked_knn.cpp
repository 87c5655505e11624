#include "tracked_knn.hpp"

#include <cstdint>
#include <cstring>

#include "tracking_test.hpp"
#include "util/parallel.hpp"

namespace robicp {

namespace {
constexpr int kMaxTracked = 65;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kReach = 1.25f;  // search radius / max_dist
#if defined(ROBICP_TRACKING_SSE)
constexpr bool kFourLanes = true;
#else
constexpr bool kFourLanes = false;  // tracking_test.hpp's Float4 needs SSE
#endif

// A tracked set of 4 sorted by its new distances d: a 5-comparator sorting network on keys (distance bits, member
// index), which orders as a stable insertion sort does, without its data-dependent branches. Invalid members
// sort last. Returns the number of valid members.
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

#if defined(ROBICP_TRACKING_SSE)
using detail::Float4;

// Columns c .. c + 3 of a 3 x N column-major float matrix (12 floats from p) as x, y, z lanes.
void columns4(const float* p, Float4* xyz) {
  const __m128 a = _mm_loadu_ps(p), b = _mm_loadu_ps(p + 4), c = _mm_loadu_ps(p + 8);  // x0y0z0x1 y1z1x2y2 z2x3y3z3
  xyz[0] = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 2, 3, 0)), _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2)),
                          _MM_SHUFFLE(2, 0, 1, 0));
  xyz[1] = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)), _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)),
                          _MM_SHUFFLE(2, 0, 2, 0));
  xyz[2] = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)), _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)),
                          _MM_SHUFFLE(2, 0, 2, 0));
}

// The tracked members' coordinates of 4 queries (per query 4 x, 4 y, 4 z from t) as member by member lanes.
void members4(const float* t, Float4 (*xyz)[4]) {
  for (int l = 0; l < 4; ++l)
    for (int d = 0; d < 3; ++d) xyz[d][l] = _mm_loadu_ps(t + 12 * l + 4 * d);
  for (int d = 0; d < 3; ++d) _MM_TRANSPOSE4_PS(xyz[d][0].v, xyz[d][1].v, xyz[d][2].v, xyz[d][3].v);
}
#endif

// A tracked set of 4's new squared distances d and the outsiders' least distance, for one query (F = float) or
// four (F = Float4, a query per lane).
template <class F>
void four_member_distances(const F* q, const F* anchor, const F (*member)[4], F d_out, F* d, F& outsider_min) {
  for (int j = 0; j < 4; ++j)
    d[j] = detail::scan_distance2(member[0][j] - q[0], member[1][j] - q[1], member[2][j] - q[2]);
  outsider_min = d_out - detail::eigen_norm(q[0] - anchor[0], q[1] - anchor[1], q[2] - anchor[2]);
}
}  // namespace

// The k = 3 test (detail::three_of_four_are_nearest) of queries [begin, begin + lanes) with full tracked sets:
// per lane whether it passes, its bound, its members' new distances and its outsiders' least distance.
struct TrackedKnn::ThreeOfFour {
  Index begin = 0;
  int lanes = 0;
  unsigned passes = 0;
  float bound[4], d[4][4], outsider_min[4];
};

TrackedKnn::TrackedKnn(const NeighbourSearch& tree, int k, float max_dist, int extra)
    : tree_(tree),
      k_(std::clamp(k, 1, kMaxTracked - 1)),
      tracked_(std::min(k_ + std::max(extra, 1), kMaxTracked)),
      max_dist_(max_dist) {}

void TrackedKnn::update(const Matrix3Xf& queries) {
  const Index n = queries.cols();
  const bool first = anchors_.cols() != n;
  if (first) {
    anchors_ = queries;
    tracked_ids_.assign(static_cast<size_t>(n * tracked_), -1);
    tracked_d_.assign(static_cast<size_t>(n * tracked_), kInf);
    tracked_xyz_.assign(static_cast<size_t>(n * 3 * tracked_), kInf);
    ids_.assign(static_cast<size_t>(n * k_), -1);
    dists2_.assign(static_cast<size_t>(n * k_), kInf);
    chunk_searched_.assign(static_cast<size_t>(chunk_count(n, kChunk)), 0);
  }
  // Fixed chunks, each with its own packets: the same answers whatever the threads (util/parallel.hpp).
  parallel_chunks(static_cast<Index>(chunk_searched_.size()), [&](Index c) {
    chunk_searched_[static_cast<size_t>(c)] = update_range(queries, c * kChunk, std::min(n, (c + 1) * kChunk), first);
  });
  searched_ = 0;
  for (const Index s : chunk_searched_) searched_ += s;
}

Index TrackedKnn::update_range(const Matrix3Xf& queries, Index begin, Index end, bool first) {
  // The searched ones go to the tree kPacket at a time, in spatial order.
  const float reach = max_dist_ * kReach;
  Index pending[NeighbourSearch::kPacket];
  float bounds[NeighbourSearch::kPacket];
  int count = 0;
  Index searched = 0;
  Index last = -1;  // the last query searched (its answer is known)
  ThreeOfFour three;
  three.begin = begin;
  for (Index i = begin; i < end; ++i) {
    float bound = kInf;  // squared distance that the tracked set's members are all within, now
    if (first) {
      // No tracked set yet: the last searched query is a neighbour (spatial order) and its distinct answers
      // bound this one's tracked_-th distance.
      if (last >= 0) bound = tree_.bound_of(queries.col(i).data(), tracked_ids_.data() + last * tracked_, tracked_);
    } else if (reuse(queries, i, end, three, bound)) {
      continue;
    }
    pending[count] = i;
    // The members' new distances bound the tracked_-th neighbour, so the search prunes from the first node.
    // Searched a guard band beyond max_dist, so a query with no neighbour in range still learns how far the
    // nearest outsider is and can skip the tree while it moves less than that.
    bounds[count++] = std::min(reach * reach, bound);
    if (count == NeighbourSearch::kPacket) {
      last = pending[count - 1];
      searched += search(queries, pending, bounds, count);
    }
  }
  return searched + search(queries, pending, bounds, count);
}

int TrackedKnn::search(const Matrix3Xf& queries, const Index* which, const float* bounds, int& count) {
  const float* q[NeighbourSearch::kPacket];
  int* t_ids[NeighbourSearch::kPacket];
  float* t_d[NeighbourSearch::kPacket];
  float* t_xyz[NeighbourSearch::kPacket];
  for (int l = 0; l < count; ++l) {
    q[l] = queries.col(which[l]).data();
    t_ids[l] = tracked_ids_.data() + which[l] * tracked_;
    t_d[l] = tracked_d_.data() + which[l] * tracked_;
    t_xyz[l] = tracked_xyz_.data() + which[l] * 3 * tracked_;
  }
  tree_.knn_packet(count, q, tracked_, t_ids, t_d, bounds, t_xyz);
  const float in_range2 = max_dist_ * max_dist_;
  for (int l = 0; l < count; ++l) {
    const Index i = which[l];
    anchors_.col(i) = queries.col(i);
    for (int j = 0; j < k_; ++j) {
      const bool in_range = t_ids[l][j] >= 0 && t_d[l][j] <= in_range2;
      ids_[i * k_ + j] = in_range ? t_ids[l][j] : -1;
      dists2_[i * k_ + j] = in_range ? t_d[l][j] : kInf;
    }
    int j = 0;
#if defined(ROBICP_TRACKING_SSE)
    for (; j + 4 <= tracked_; j += 4) _mm_storeu_ps(t_d[l] + j, _mm_sqrt_ps(_mm_loadu_ps(t_d[l] + j)));  // exactly rounded
#endif
    for (; j < tracked_; ++j) t_d[l][j] = std::sqrt(t_d[l][j]);
  }
  const int searched = count;
  count = 0;
  return searched;
}

// True (and the answer written: the members' new distances) if no outsider can have come closer than them. Else
// `bound` is a squared distance that tracked_ distinct points are within, or stays as it is.
bool TrackedKnn::reuse(const Matrix3Xf& queries, Index i, Index end, ThreeOfFour& three, float& bound) {
  const int* t_ids = tracked_ids_.data() + i * tracked_;
  int ids[kMaxTracked];
  float d2[kMaxTracked];
  if (k_ == 3 && tracked_ == 4 && t_ids[3] >= 0) {  // the paper's k = 3 with a full set
    if (i >= three.begin + three.lanes) test_three_of_four(queries, i, end, three);
    const int lane = static_cast<int>(i - three.begin);
    if ((three.passes >> lane & 1u) == 0) {
      bound = three.bound[lane];
      return false;
    }
    sorted_four(three.d[lane], t_ids, ids, d2);  // passed: accept's test would repeat the same operations
    write_answer(i, ids, d2, 3);
    return true;
  }
  const float* q = queries.col(i).data();
  const float* x = tracked_xyz_.data() + i * 3 * tracked_;
  const float* t_d = tracked_d_.data() + i * tracked_;
  // Outsiders were at least as far from the anchor as the last tracked neighbour (or the search reach if the
  // set is not full).
  const float d_out = t_ids[tracked_ - 1] >= 0 ? t_d[tracked_ - 1] : max_dist_ * kReach;
  float outsider_min;
  if (tracked_ == 4) {  // the distances once, then a sort without branches
    float d[4];
    four_member_distances(q, anchors_.col(i).data(), reinterpret_cast<const float(*)[4]>(x), d_out, d, outsider_min);
    return accept(i, ids, d2, sorted_four(d, t_ids, ids, d2), outsider_min, bound);
  }
  outsider_min = d_out - detail::eigen_norm(q[0] - anchors_(0, i), q[1] - anchors_(1, i), q[2] - anchors_(2, i));
  return accept(i, ids, d2, sorted_members(q, i, ids, d2), outsider_min, bound);
}

// The k = 3 test of query i and, where there are, the 3 after it (all lanes with a full set or not: the caller
// reads only the full ones'), in SSE lanes; the last queries (all without SSE) one at a time.
void TrackedKnn::test_three_of_four(const Matrix3Xf& queries, Index i, Index end, ThreeOfFour& out) const {
  const float* td = tracked_d_.data() + i * 4;
  out.begin = i;
  if (!kFourLanes || i + 4 > end) {
    out.lanes = 1;
    const auto* member = reinterpret_cast<const float(*)[4]>(tracked_xyz_.data() + i * 12);
    four_member_distances(queries.col(i).data(), anchors_.col(i).data(), member, td[3], out.d[0], out.outsider_min[0]);
    out.passes = detail::three_of_four_are_nearest(out.d[0], out.outsider_min[0], max_dist_, true, out.bound[0]);
    return;
  }
#if defined(ROBICP_TRACKING_SSE)
  out.lanes = 4;
  Float4 q[3], anchor[3], member[3][4], d[4], outsider_min, bound;
  columns4(queries.col(i).data(), q);
  columns4(anchors_.col(i).data(), anchor);
  members4(tracked_xyz_.data() + i * 12, member);
  four_member_distances(q, anchor, member, Float4(_mm_setr_ps(td[3], td[7], td[11], td[15])), d, outsider_min);
  const Float4 all(_mm_castsi128_ps(_mm_set1_epi32(-1)));
  const Float4 passes = detail::three_of_four_are_nearest(d, outsider_min, Float4(max_dist_), all, bound);
  _mm_storeu_ps(out.bound, bound.v);
  _mm_storeu_ps(out.outsider_min, outsider_min.v);
  _MM_TRANSPOSE4_PS(d[0].v, d[1].v, d[2].v, d[3].v);  // back to query by query
  for (int l = 0; l < 4; ++l) _mm_storeu_ps(out.d[l], d[l].v);
  out.passes = static_cast<unsigned>(_mm_movemask_ps(passes.v));
#endif
}

// The members' new squared distances from q, closest first (equal ones in tracked order), into ids / d2; returns
// how many members there are. Coordinates come from the tracked set.
int TrackedKnn::sorted_members(const float* q, Index i, int* ids, float* d2) const {
  const int* t_ids = tracked_ids_.data() + i * tracked_;
  const float* x = tracked_xyz_.data() + i * 3 * tracked_;
  const float* y = x + tracked_;
  const float* z = y + tracked_;
  int members = 0;
  for (int j = 0; j < tracked_; ++j) {
    if (t_ids[j] < 0) continue;
    const float dist = detail::scan_distance2(x[j] - q[0], y[j] - q[1], z[j] - q[2]);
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

// reuse's verdict from the members' new distances (ids / d2, closest first): true, and the answer written, if no
// outsider can have come closer.
bool TrackedKnn::accept(Index i, const int* ids, const float* d2, int members, float outsider_min, float& bound) {
  // The tracked_ members (distinct: one search's answer) bound the tracked_-th neighbour.
  if (members == tracked_) bound = NeighbourSearch::bound_covering(d2[tracked_ - 1]);
  const int have = std::min(members, k_);
  const float kth = have > 0 ? std::sqrt(d2[have - 1]) : 0.f;
  if (!detail::members_are_nearest(kth, outsider_min, max_dist_, have == k_)) return false;
  write_answer(i, ids, d2, have);
  return true;
}

// The answer of query i: its `have` closest members (ids / d2, closest first) within max_dist, -1 beyond.
void TrackedKnn::write_answer(Index i, const int* ids, const float* d2, int have) {
  int* out_ids = ids_.data() + i * k_;
  float* out_d2 = dists2_.data() + i * k_;
  const float max_d2 = max_dist_ * max_dist_;
  for (int j = 0; j < k_; ++j) {
    const bool in_range = j < have && d2[j] <= max_d2;
    out_ids[j] = in_range ? ids[j] : -1;
    out_d2[j] = in_range ? d2[j] : kInf;
  }
}

}  // namespace robicp
