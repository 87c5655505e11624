#include "robicp/matching/kdtree.hpp"

#include <algorithm>
#include <cstring>
#include <nanoflann.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace robicp {

namespace {
// nanoflann's dataset interface over a 3 x N column-major float matrix.
struct CloudAdaptor {
  const Matrix3Xf& pts;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(pts.cols()); }
  float kdtree_get_pt(size_t i, size_t d) const { return pts(static_cast<Index>(d), static_cast<Index>(i)); }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

constexpr int kBlock = 8;  // points scanned at once in a leaf

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor, float, int>,
                                                 CloudAdaptor, 3, int>;

// k-best result set whose bound starts at `bound`: the max distance, or a distance that k known points are
// within (so the search prunes from the first node).
class BoundedKnn {
 public:
  BoundedKnn(int k, int* ids, float* d2, float bound) : k_(k), ids_(ids), d2_(d2) {
    std::fill(ids_, ids_ + k_, -1);
    std::fill(d2_, d2_ + k_, bound);
  }
  // Inserts (dist, id), closer than the current k-th (the only offers a leaf scan makes), keeping the k
  // best sorted.
  void addPoint(float dist, int id) {
    int i = k_ - 1;
    for (; i > 0 && d2_[i - 1] > dist; --i) {
      d2_[i] = d2_[i - 1];
      ids_[i] = ids_[i - 1];
    }
    d2_[i] = dist;
    ids_[i] = id;
  }
  void offer(float dist, int id) {
    if (dist < worstDist()) addPoint(dist, id);
  }
  float worstDist() const { return d2_[k_ - 1]; }

 private:
  int k_;
  int* ids_;
  float* d2_;
};

#if defined(__SSE2__)
// BoundedKnn's k best for k <= 32, inserted without branches: 4 lanes at a time, every lane takes
// min(own, max(left neighbour, new)) -- the sorted array shifted right from the first lane above the new
// distance -- and the ids follow the same lane masks. Same order as BoundedKnn (a new point goes after
// equal ones); the element-shift loop and its mispredicted exit were ~40 % of an all-kNN walk at k = 20.
class SimdKnn {
 public:
  static constexpr int kMax = 32;

  SimdKnn() = default;
  SimdKnn(int k, float bound) { reset(k, bound); }
  void reset(int k, float bound) {
    k_ = k;
    vecs_ = (k + 3) / 4;
    for (int v = 0; v < vecs_; ++v) {
      _mm_store_ps(d2_ + 4 * v, _mm_set1_ps(bound));
      _mm_store_si128(reinterpret_cast<__m128i*>(ids_) + v, _mm_set1_epi32(-1));
    }
  }
  void addPoint(float dist, int id) {
    const __m128 d = _mm_set1_ps(dist);
    const __m128i nid = _mm_set1_epi32(id);
    __m128i prev_d = _mm_setzero_si128(), prev_id = _mm_setzero_si128();  // lane 0's left: 0 <= any distance
    auto* ids = reinterpret_cast<__m128i*>(ids_);
    for (int v = 0; v < vecs_; ++v) {
      const __m128i own_d = _mm_load_si128(reinterpret_cast<const __m128i*>(d2_) + v), own_id = ids[v];
      const __m128 own = _mm_castsi128_ps(own_d);
      const __m128 left = _mm_castsi128_ps(_mm_or_si128(_mm_slli_si128(own_d, 4), _mm_srli_si128(prev_d, 12)));
      const __m128i left_id = _mm_or_si128(_mm_slli_si128(own_id, 4), _mm_srli_si128(prev_id, 12));
      const __m128i moves = _mm_castps_si128(_mm_cmpgt_ps(own, d));     // lanes at or after the new one
      const __m128i shifted = _mm_castps_si128(_mm_cmpgt_ps(left, d));  // lanes after it
      _mm_store_ps(d2_ + 4 * v, _mm_min_ps(own, _mm_max_ps(left, d)));
      const __m128i moved_id = _mm_or_si128(_mm_and_si128(shifted, left_id), _mm_andnot_si128(shifted, nid));
      ids[v] = _mm_or_si128(_mm_and_si128(moves, moved_id), _mm_andnot_si128(moves, own_id));
      prev_d = own_d;
      prev_id = own_id;
    }
  }
  // A scan's candidate, inserted without re-testing it against the k-th: the insertion is a no-op for a
  // distance not below it (lanes past k - 1 are never read), and cheaper than the mispredicted test, even at
  // k = 20 (BM_Filter*: -5 %).
  void offer(float dist, int id) { addPoint(dist, id); }
  float worstDist() const { return d2_[k_ - 1]; }
  void copy_to(int* ids, float* d2) const {
    std::copy(ids_, ids_ + k_, ids);
    std::copy(d2_, d2_ + k_, d2);
  }

 private:
  int k_ = 0, vecs_ = 0;
  alignas(16) float d2_[kMax];
  alignas(16) int ids_[kMax];
};
#endif

// The k best of a search from `bound` into ids/d2 (as slots): SimdKnn where it applies, else BoundedKnn.
template <class Search>
void k_best(int k, int* ids, float* d2, float bound, Search&& search) {
#if defined(__SSE2__)
  if (k <= SimdKnn::kMax) {
    SimdKnn result(k, bound);
    search(result);
    result.copy_to(ids, d2);
    return;
  }
#endif
  BoundedKnn result(k, ids, d2, bound);
  search(result);
}

}  // namespace

// nanoflann builds the tree; searches walk a compact copy of it: nodes in depth-first order (the first child
// follows its parent) of 16 bytes, points in leaf order ("slots") as x, y, z arrays scanned 8 at a time.
// Same walk as nanoflann's searchLevel (incremental distance to the cell, nearer child first, strict offers
// against the current k-th), so the same answers, without the adaptor's indirections. Slots are mapped back
// to the caller's ids at the boundary.
struct KdTree::Impl {
  struct Node {
    float lo, hi;  // the children's extents along dim: left child <= lo, right child >= hi
    int a, b;      // internal: a = dim, b = index of the second child; leaf: a = -1 - begin, b = end
  };
  std::vector<int> original;   // slot -> caller's id
  std::vector<Node> nodes;
  std::vector<float> x, y, z;  // coordinates by slot, padded with NaN to a whole block past the end
  std::vector<float> leaf_box;  // per leaf, in node order: its points' lo x, y, z, hi x, y, z (see box_of)
  Eigen::Vector3f lo, hi;      // bounding box

  Impl(const Matrix3Xf& pts, int leaf) {
    CloudAdaptor adaptor{pts};
    Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(leaf)));
    tree.buildIndex();
    original.assign(tree.vAcc.begin(), tree.vAcc.end());
    const size_t n = original.size();
    for (std::vector<float>* row : {&x, &y, &z}) row->assign(n + kBlock, std::numeric_limits<float>::quiet_NaN());
    for (size_t j = 0; j < n; ++j) {
      const auto p = pts.col(original[j]);
      x[j] = p.x();
      y[j] = p.y();
      z[j] = p.z();
    }
    if (n > 0) {
      copy_node(tree.root_node);
      lo = pts.rowwise().minCoeff();
      hi = pts.rowwise().maxCoeff();
    }
  }

  int copy_node(const Tree::Node* node) {
    const int me = static_cast<int>(nodes.size());
    nodes.emplace_back();
    if (node->child1 == nullptr && node->child2 == nullptr) {
      const int begin = static_cast<int>(node->node_type.lr.left), end = static_cast<int>(node->node_type.lr.right);
      nodes[static_cast<size_t>(me)] = {0, 0, -1 - begin, end};
      // The leaf's points' box; its position goes, as an int's bits, in the node's lo (unused by a leaf).
      const int at = static_cast<int>(leaf_box.size());
      std::memcpy(&nodes[static_cast<size_t>(me)].lo, &at, sizeof at);
      float b[6] = {x[begin], y[begin], z[begin], x[begin], y[begin], z[begin]};
      for (int j = begin; j < end; ++j) {
        const float c[3] = {x[j], y[j], z[j]};
        for (int d = 0; d < 3; ++d) b[d] = std::min(b[d], c[d]), b[3 + d] = std::max(b[3 + d], c[d]);
      }
      leaf_box.insert(leaf_box.end(), b, b + 6);
      return me;
    }
    copy_node(node->child1);
    const int second = copy_node(node->child2);
    nodes[static_cast<size_t>(me)] = {node->node_type.sub.divlow, node->node_type.sub.divhigh, node->node_type.sub.divfeat, second};
    return me;
  }

  template <class Result>
  void search(const float* q, Result& result) const {
    if (nodes.empty()) return;
    float off[3], mind = 0;
    for (int d = 0; d < 3; ++d) {
      const float o = q[d] < lo[d] ? q[d] - lo[d] : q[d] > hi[d] ? q[d] - hi[d] : 0.f;
      off[d] = o * o;
      mind += off[d];
    }
    walk(q, 0, mind, off, result);
  }

  template <class Result>
  void walk(const float* q, int at, float mind, float* off, Result& result) const {
    const Node& n = nodes[static_cast<size_t>(at)];
    if (n.a < 0) return scan(q, -1 - n.a, n.b, result);
    const int dim = n.a;
    const float d1 = q[dim] - n.lo, d2 = q[dim] - n.hi;
    const bool left = d1 + d2 < 0;
    const float cut = left ? d2 * d2 : d1 * d1;
    walk(q, left ? at + 1 : n.b, mind, off, result);
    const float old = off[dim];
    mind += cut - old;
    if (mind <= result.worstDist()) {
      off[dim] = cut;
      walk(q, left ? n.b : at + 1, mind, off, result);
      off[dim] = old;
    }
  }

#if defined(__SSE2__)
  // Up to 8 queries walking together, in two SSE vectors of 4 lanes: per lane its coordinates, its
  // incremental distance to the current cell (per-dimension offsets as in walk), its bound and its result.
  template <class Result>
  struct Packet {
    static constexpr int kLanes = 8;
    alignas(16) float q[3][kLanes];
    alignas(16) float off[3][kLanes];
    alignas(16) float worst[kLanes];
    Result* result[kLanes];
    const float* query[kLanes];
  };

  // One node for the lanes in `active` (bit l: lane l), whose distances to the node's cell are `mind`.
  // Each lane prunes on its own bound exactly as walk does; the two children go in the order most lanes
  // prefer (a lane whose near child comes second only sees a looser bound there, never a wrong answer).
  template <class Result>
  void walk_packet(Packet<Result>& p, int at, const __m128 (&mind)[2], unsigned active) const {
    const Node& n = nodes[static_cast<size_t>(at)];
    if (n.a < 0) {
      active &= near_box(p, n);
      for (unsigned m = active; m != 0; m &= m - 1) {
        const int l = __builtin_ctz(m);
        scan(p.query[l], -1 - n.a, n.b, *p.result[l]);
        p.worst[l] = p.result[l]->worstDist();
      }
      return;
    }
    const int dim = n.a;
    __m128 d1[2], d2[2];
    unsigned left_near = 0;
    for (int v = 0; v < 2; ++v) {
      const __m128 qd = _mm_load_ps(p.q[dim] + 4 * v);
      d1[v] = _mm_sub_ps(qd, _mm_set1_ps(n.lo));
      d2[v] = _mm_sub_ps(qd, _mm_set1_ps(n.hi));
      left_near |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmplt_ps(_mm_add_ps(d1[v], d2[v]), _mm_setzero_ps()))) << (4 * v);
    }
    const bool left_first = 2 * lanes(left_near & active) >= lanes(active);
    visit_child(p, n, at, dim, mind, active, left_near, d1, d2, left_first);
    visit_child(p, n, at, dim, mind, active, left_near, d1, d2, !left_first);
  }

  // The left (at + 1) or right (n.b) child of node n for the lanes still within their bound of its cell: lanes
  // on its side keep their offset along dim, the others take the distance to the split (walk's `cut`).
  template <class Result>
  void visit_child(Packet<Result>& p, const Node& n, int at, int dim, const __m128 (&mind)[2], unsigned active,
                   unsigned left_near, const __m128 (&d1)[2], const __m128 (&d2)[2], bool left) const {
    const unsigned near = left ? left_near : ~left_near;
    __m128 child_mind[2], old[2];
    unsigned reach = 0;
    for (int v = 0; v < 2; ++v) {
      old[v] = _mm_load_ps(p.off[dim] + 4 * v);
      const __m128 cut = left ? _mm_mul_ps(d1[v], d1[v]) : _mm_mul_ps(d2[v], d2[v]);
      const __m128 keep = _mm_castsi128_ps(lane_mask((near >> (4 * v)) & 15u));
      const __m128 off = _mm_or_ps(_mm_and_ps(keep, old[v]), _mm_andnot_ps(keep, cut));
      child_mind[v] = _mm_add_ps(mind[v], _mm_sub_ps(off, old[v]));  // walk's mind + (cut - old); + 0 if kept
      _mm_store_ps(p.off[dim] + 4 * v, off);
      reach |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(child_mind[v], _mm_load_ps(p.worst + 4 * v)))) << (4 * v);
    }
    if ((active & reach) != 0) walk_packet(p, left ? at + 1 : n.b, child_mind, active & reach);
    for (int v = 0; v < 2; ++v) _mm_store_ps(p.off[dim] + 4 * v, old[v]);
  }

  // Leaf's points' box: lo x, y, z, hi x, y, z.
  const float* box_of(const Node& leaf) const {
    int at;
    std::memcpy(&at, &leaf.lo, sizeof at);
    return leaf_box.data() + at;
  }

  // The lanes whose bound reaches the box of leaf n's points (tighter than its cell: ~40 % of the leaves a
  // study iteration's walk reaches are not). A box's distance never exceeds its points' (same float operations
  // on smaller gaps), so a lane skips no point its bound would take.
  template <class Result>
  unsigned near_box(const Packet<Result>& p, const Node& n) const {
    const float* b = box_of(n);
    unsigned near = 0;
    for (int v = 0; v < 2; ++v) {
      __m128 sum = _mm_setzero_ps();
      for (int d = 0; d < 3; ++d) {
        const __m128 qd = _mm_load_ps(p.q[d] + 4 * v);
        const __m128 g = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_set1_ps(b[d]), qd), _mm_sub_ps(qd, _mm_set1_ps(b[3 + d]))),
                                    _mm_setzero_ps());
        sum = d == 0 ? _mm_mul_ps(g, g) : _mm_add_ps(sum, _mm_mul_ps(g, g));
      }
      near |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmplt_ps(sum, _mm_load_ps(p.worst + 4 * v)))) << (4 * v);
    }
    return near;
  }

  // Number of lanes in an 8-lane mask (no popcnt instruction in the x86-64 baseline).
  static int lanes(unsigned m) {
    m = m - ((m >> 1) & 0x55u);
    m = (m & 0x33u) + ((m >> 2) & 0x33u);
    return static_cast<int>((m + (m >> 4)) & 0x0fu);
  }

  // All-ones in the lanes of the 4 bits of m.
  static __m128i lane_mask(unsigned m) {
    return _mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(static_cast<int>(m)), _mm_setr_epi32(1, 2, 4, 8)),
                           _mm_setr_epi32(1, 2, 4, 8));
  }

  // Starts the packet at the root with each lane's distance to the bounding box (as search does).
  template <class Result>
  void search_packet(Packet<Result>& p, int count) const {
    if (nodes.empty() || count == 0) return;
    alignas(16) float mind[Packet<Result>::kLanes] = {};
    for (int l = 0; l < count; ++l)
      for (int d = 0; d < 3; ++d) {
        const float qd = p.q[d][l];
        const float o = qd < lo[d] ? qd - lo[d] : qd > hi[d] ? qd - hi[d] : 0.f;
        p.off[d][l] = o * o;
        mind[l] += p.off[d][l];
      }
    const __m128 m[2] = {_mm_load_ps(mind), _mm_load_ps(mind + 4)};
    walk_packet(p, 0, m, (1u << count) - 1);
  }
#endif

  // Offers the points of slots [begin, end) closer than the current k-th: distances of up to 64 points in
  // SIMD, 8 at a time, one bit mask of those below the bound at entry, then only those (offer: a no-op for one
  // the shrinking bound has passed). One branch per 64 points instead of one per 8: those mispredicted.
  template <class Result>
  void scan(const float* q, int begin, int end, Result& result) const {
#if defined(__SSE2__)
    const __m128 qx = _mm_set1_ps(q[0]), qy = _mm_set1_ps(q[1]), qz = _mm_set1_ps(q[2]);
    const float *px = x.data(), *py = y.data(), *pz = z.data();
    auto dist = [&](int j) {  // (dx^2 + dy^2) + dz^2, the order of the scalar formula
      const __m128 dx = _mm_sub_ps(_mm_loadu_ps(px + j), qx);
      const __m128 dy = _mm_sub_ps(_mm_loadu_ps(py + j), qy);
      const __m128 dz = _mm_sub_ps(_mm_loadu_ps(pz + j), qz);
      return _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    };
    constexpr int kChunk = 64;
    alignas(16) float d[kChunk];
    for (int c0 = begin; c0 < end; c0 += kChunk) {
      const int n = std::min(kChunk, end - c0);
      const __m128 bound = _mm_set1_ps(result.worstDist());
      std::uint64_t mask = 0;
      for (int j = 0; j < n; j += kBlock) {
        const __m128 lo = dist(c0 + j), hi = dist(c0 + j + 4);
        _mm_store_ps(d + j, lo);
        _mm_store_ps(d + j + 4, hi);
        const unsigned m = static_cast<unsigned>(_mm_movemask_ps(_mm_cmplt_ps(lo, bound)) |
                                                 (_mm_movemask_ps(_mm_cmplt_ps(hi, bound)) << 4));
        mask |= std::uint64_t{m} << j;
      }
      if (n < kChunk) mask &= (std::uint64_t{1} << n) - 1;  // the next leaf's points follow
      for (; mask != 0; mask &= mask - 1) {
        const int u = __builtin_ctzll(mask);
        result.offer(d[u], c0 + u);
      }
    }
#else
    using Block = Eigen::Array<float, kBlock, 1>;
    for (int j0 = begin; j0 < end; j0 += kBlock) {
      const Block dx = Eigen::Map<const Block>(x.data() + j0) - q[0];
      const Block dy = Eigen::Map<const Block>(y.data() + j0) - q[1];
      const Block dz = Eigen::Map<const Block>(z.data() + j0) - q[2];
      const Block d = dx * dx + dy * dy + dz * dz;
      for (int u = 0; u < kBlock && j0 + u < end; ++u)
        result.offer(d[u], j0 + u);
    }
#endif
  }
};

KdTree::KdTree(Matrix3Xf points, int leaf_size) : points_(std::move(points)) {
  impl_ = std::make_unique<Impl>(points_, std::max(1, leaf_size));
}

KdTree::~KdTree() = default;

// Slots back to the caller's ids; empty slots get distance inf.
static int finish(int k, int* ids, float* d2, const std::vector<int>& original) {
  int found = 0;
  for (int j = 0; j < k; ++j) {
    if (ids[j] < 0) {
      d2[j] = std::numeric_limits<float>::infinity();
    } else {
      ids[j] = original[static_cast<size_t>(ids[j])];
      ++found;
    }
  }
  return found;
}

int KdTree::knn(const float* q, int k, int* ids, float* d2, float max_dist2) const {
  if (k <= 0) return 0;
  if (size() == 0) {
    std::fill_n(ids, k, -1);
    std::fill_n(d2, k, std::numeric_limits<float>::infinity());
    return 0;
  }
  k_best(k, ids, d2, max_dist2, [&](auto& result) { impl_->search(q, result); });
  return finish(k, ids, d2, impl_->original);
}

int KdTree::knn_seeded(const float* q, int k, const int* seeds, int n_seeds, int* ids, float* d2,
                       float max_dist2) const {
  if (k <= 0) return 0;
  constexpr int kMaxSeeds = 64;
  if (size() == 0 || n_seeds < k || k > kMaxSeeds) return knn(q, k, ids, d2, max_dist2);
  // Only k distinct valid points bound the k-th neighbour: an invalid or repeated seed voids the bound.
  int valid[kMaxSeeds];
  for (int s = 0; s < k; ++s) {
    const bool ok = seeds[s] >= 0 && seeds[s] < size() && std::find(seeds, seeds + s, seeds[s]) == seeds + s;
    valid[s] = ok ? seeds[s] : -1;
  }
  k_best(k, ids, d2, bound_of(q, valid, k, max_dist2), [&](auto& result) { impl_->search(q, result); });
  return finish(k, ids, d2, impl_->original);
}

float KdTree::bound_of(const float* q, const int* ids, int n, float cap) const {
  const Eigen::Map<const Eigen::Vector3f> qv(q);
  float worst = 0;
  for (int j = 0; j < n; ++j) {
    if (ids[j] < 0) return cap;  // fewer than n candidates: no bound
    worst = std::max(worst, (points_.col(ids[j]) - qv).squaredNorm());
  }
  return std::min(cap, bound_covering(worst));
}

void KdTree::knn_packet(int count, const float* const* queries, int k, int* const* ids, float* const* dists2,
                        const float* max_dist2, float* const* xyz) const {
  count = std::clamp(count, 0, kPacket);
  if (count == 0) return;
  constexpr float kInf = std::numeric_limits<float>::infinity();
#if defined(__SSE2__)
  if (k > 0 && k <= SimdKnn::kMax && size() > 0) {
    using P = Impl::Packet<SimdKnn>;
    P p;
    SimdKnn results[P::kLanes];
    for (int l = 0; l < P::kLanes; ++l) {
      const int src = l < count ? l : 0;  // idle lanes: a copy of lane 0, never active
      for (int d = 0; d < 3; ++d) p.q[d][l] = queries[src][d];
      p.query[l] = queries[src];
      results[l].reset(k, l < count ? max_dist2[l] : 0.f);
      p.result[l] = &results[l];
      p.worst[l] = results[l].worstDist();
    }
    impl_->search_packet(p, count);
    for (int l = 0; l < count; ++l) {
      p.result[l]->copy_to(ids[l], dists2[l]);
      if (xyz != nullptr)  // from the slots just scanned, still in cache
        for (int j = 0; j < k; ++j) {
          const int s = ids[l][j];
          const size_t at = static_cast<size_t>(s < 0 ? 0 : s);
          xyz[l][j] = s < 0 ? kInf : impl_->x[at];
          xyz[l][k + j] = s < 0 ? kInf : impl_->y[at];
          xyz[l][2 * k + j] = s < 0 ? kInf : impl_->z[at];
        }
      finish(k, ids[l], dists2[l], impl_->original);
    }
    return;
  }
#endif
  for (int l = 0; l < count; ++l) {
    knn(queries[l], k, ids[l], dists2[l], max_dist2[l]);
    if (xyz != nullptr)
      for (int j = 0; j < k; ++j)
        for (int d = 0; d < 3; ++d) xyz[l][d * k + j] = ids[l][j] < 0 ? kInf : points_(d, ids[l][j]);
  }
}

void KdTree::knn_all(int k, int* ids, float* dists2, float max_dist2) const {
  if (k <= 0) return;
  const Impl& t = *impl_;
  const float* q[kPacket];
  int* out_ids[kPacket];
  float* out_d2[kPacket];
  float bounds[kPacket];
  const std::vector<int> none(static_cast<size_t>(k), -1);
  const float* seed_q[kPacket] = {points_.data()};  // the last packet's queries and answers (none at first)
  const int* seed_ids[kPacket] = {none.data()};
  int seeds = 1;
  const size_t n = t.original.size();
  for (size_t s = 0; s < n; s += kPacket) {
    // Leaf order: a packet's queries are neighbours of the last packet's. The answer of the nearest of those
    // bounds each search from the start (offers per query at k = 20: 42 -> 36 against the last query's).
    const int count = static_cast<int>(std::min<size_t>(kPacket, n - s));
    for (int l = 0; l < count; ++l) {
      const int id = t.original[s + static_cast<size_t>(l)];
      q[l] = points_.col(id).data();
      out_ids[l] = ids + static_cast<Index>(id) * k;
      out_d2[l] = dists2 + static_cast<Index>(id) * k;
      int nearest = 0;
      float nearest_d2 = std::numeric_limits<float>::infinity();
      for (int j = 0; j < seeds; ++j) {
        const float dx = seed_q[j][0] - q[l][0], dy = seed_q[j][1] - q[l][1], dz = seed_q[j][2] - q[l][2];
        const float d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < nearest_d2) nearest_d2 = d2, nearest = j;
      }
      bounds[l] = bound_of(q[l], seed_ids[nearest], k, max_dist2);
    }
    knn_packet(count, q, k, out_ids, out_d2, bounds);
    for (int l = 0; l < count; ++l) seed_q[l] = q[l], seed_ids[l] = out_ids[l];
    seeds = count;
  }
}

}  // namespace robicp
