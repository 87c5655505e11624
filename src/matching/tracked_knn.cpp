#include "robicp/matching/tracked_knn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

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
  for (Index i = 0; i < n; ++i) {
    const float* q = queries.col(i).data();
    float bound = kInf;  // squared distance that the tracked set's members are all within, now
    if (first) {
      // No tracked set yet: the last searched query is a neighbour (spatial order) and its kk distinct
      // answers bound this one's kk-th distance.
      if (last >= 0) bound = tree_.bound_of(q, tracked_ids_.data() + last * kk_, kk_);
    } else if (reuse(q, i, bound)) {
      continue;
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
