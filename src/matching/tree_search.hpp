// The kd-tree's searches, compiled once per instruction set: kdtree.cpp includes this file for the baseline
// (SSE2), kdtree_avx2.cpp for AVX2, each in its own namespace ROBICP_ISA so that the two copies never mix.
// Only our own code is in here (no std:: or Eigen templates: the linker could pick their out-of-line copies
// from the AVX2 object for baseline callers).
//
// Same walk as nanoflann's searchLevel (incremental distance to the cell, nearer child first, strict offers
// against the current k-th), so the same answers, without the adaptor's indirections.
#include <stdint.h>

#include "tree_view.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#ifndef ROBICP_ISA
#error "define ROBICP_ISA (the namespace of this copy) before including tree_search.hpp"
#endif

namespace robicp::detail::ROBICP_ISA {

constexpr int kBlock = 8;  // points scanned at once in a leaf
constexpr float kInf = __builtin_inff();

// k-best result set whose bound starts at `bound`: the max distance, or a distance that k known points are
// within (so the search prunes from the first node).
class BoundedKnn {
 public:
  BoundedKnn(int k, int* ids, float* d2, float bound) : k_(k), ids_(ids), d2_(d2) {
    for (int j = 0; j < k_; ++j) ids_[j] = -1;
    for (int j = 0; j < k_; ++j) d2_[j] = bound;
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
// The k <= 32 best of a SIMD k-best list, sorted, in lanes (Derived::addPoint inserts).
template <class Derived>
class SortedLanes {
 public:
  static constexpr int kMax = 32;

  // A scan's candidate, inserted without re-testing it against the k-th: the insertion is a no-op for a
  // distance not below it (lanes past k - 1 are never read), and cheaper than the mispredicted test, even at
  // k = 20 (BM_Filter*: -5 %).
  void offer(float dist, int id) { static_cast<Derived*>(this)->addPoint(dist, id); }
  float worstDist() const { return d2_[k_ - 1]; }
  int slot(int j) const { return ids_[j]; }
  // The answer with slots mapped to the caller's ids by `original`; an empty slot gives -1 and +inf.
  void copy_to(int* ids, float* d2, const int* original) const {
    for (int j = 0; j < k_; ++j) {
      const int s = ids_[j];
      ids[j] = s < 0 ? -1 : original[s];
      d2[j] = s < 0 ? kInf : d2_[j];
    }
  }

 protected:
  int k_ = 0, vecs_ = 0;
  alignas(32) float d2_[kMax];
  alignas(32) int ids_[kMax];
};

// BoundedKnn's k best for k <= 32, inserted without branches: 4 lanes at a time, every lane takes
// min(own, max(left neighbour, new)) -- the sorted array shifted right from the first lane above the new
// distance -- and the ids follow the same lane masks. Same order as BoundedKnn (a new point goes after
// equal ones); the element-shift loop and its mispredicted exit were ~40 % of an all-kNN walk at k = 20.
class SimdKnn : public SortedLanes<SimdKnn> {
 public:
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
};

// SimdKnn for k <= 4, its one vector's update written out: no loop, no left neighbour from a vector before,
// SSE4.1's blends where this copy has them. Same lanes as SimdKnn, so the same answers.
class SimdKnn4 : public SortedLanes<SimdKnn4> {
 public:
  void reset(int k, float bound) {
    k_ = k;
    vecs_ = 1;
    _mm_store_ps(d2_, _mm_set1_ps(bound));
    _mm_store_si128(reinterpret_cast<__m128i*>(ids_), _mm_set1_epi32(-1));
  }
  void addPoint(float dist, int id) {
    const __m128 d = _mm_set1_ps(dist);
    const __m128i nid = _mm_set1_epi32(id);
    const __m128i own_d = _mm_load_si128(reinterpret_cast<const __m128i*>(d2_));
    const __m128i own_id = _mm_load_si128(reinterpret_cast<const __m128i*>(ids_));
    const __m128 own = _mm_castsi128_ps(own_d);
    const __m128 left = _mm_castsi128_ps(_mm_slli_si128(own_d, 4));  // lane 0's left: +0 <= any distance
    const __m128i left_id = _mm_slli_si128(own_id, 4);
    const __m128i moves = _mm_castps_si128(_mm_cmpgt_ps(own, d));
    const __m128i shifted = _mm_castps_si128(_mm_cmpgt_ps(left, d));
    _mm_store_ps(d2_, _mm_min_ps(own, _mm_max_ps(left, d)));
#if defined(__SSE4_1__)
    const __m128i ids = _mm_blendv_epi8(own_id, _mm_blendv_epi8(nid, left_id, shifted), moves);
#else
    const __m128i moved_id = _mm_or_si128(_mm_and_si128(shifted, left_id), _mm_andnot_si128(shifted, nid));
    const __m128i ids = _mm_or_si128(_mm_and_si128(moves, moved_id), _mm_andnot_si128(moves, own_id));
#endif
    _mm_store_si128(reinterpret_cast<__m128i*>(ids_), ids);
  }
};
#endif

#if defined(__AVX2__)
// SimdKnn with 8 lanes (AVX2): the shift right by one lane is a lane rotation whose lane 0 takes the previous
// vector's lane 7. Same order and answers as SimdKnn; k = 20 takes 3 vectors instead of 5 (all-kNN -9 %).
template <int V>  // vectors: k in (8 (V - 1), 8 V], a constant so the update below unrolls
class SimdKnn8 : public SortedLanes<SimdKnn8<V>> {
  using Base = SortedLanes<SimdKnn8<V>>;

 public:
  void reset(int k, float bound) {
    Base::k_ = k;
    Base::vecs_ = V;
    for (int v = 0; v < V; ++v) {
      _mm256_store_ps(Base::d2_ + 8 * v, _mm256_set1_ps(bound));
      _mm256_store_si256(reinterpret_cast<__m256i*>(Base::ids_) + v, _mm256_set1_epi32(-1));
    }
  }
  void addPoint(float dist, int id) {
    const __m256 d = _mm256_set1_ps(dist);
    const __m256i nid = _mm256_set1_epi32(id);
    const __m256i rotate = _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6);
    __m256 prev = _mm256_setzero_ps();  // lane 0's left: 0 <= any distance
    __m256i prev_id = _mm256_setzero_si256();
    float* d2 = Base::d2_;
    auto* ids = reinterpret_cast<__m256i*>(Base::ids_);
    for (int v = 0; v < V; ++v) {
      const __m256 own = _mm256_load_ps(d2 + 8 * v);
      const __m256i own_id = _mm256_load_si256(ids + v);
      const __m256 own_rot = _mm256_permutevar8x32_ps(own, rotate);
      const __m256i own_rot_id = _mm256_permutevar8x32_epi32(own_id, rotate);
      const __m256 left = _mm256_blend_ps(own_rot, prev, 0x01);
      const __m256i left_id = _mm256_blend_epi32(own_rot_id, prev_id, 0x01);
      const __m256i moves = _mm256_castps_si256(_mm256_cmp_ps(own, d, _CMP_GT_OQ));     // at or after the new one
      const __m256i shifted = _mm256_castps_si256(_mm256_cmp_ps(left, d, _CMP_GT_OQ));  // after it
      _mm256_store_ps(d2 + 8 * v, _mm256_min_ps(own, _mm256_max_ps(left, d)));
      _mm256_store_si256(ids + v, _mm256_blendv_epi8(own_id, _mm256_blendv_epi8(nid, left_id, shifted), moves));
      prev = own_rot;
      prev_id = own_rot_id;
    }
  }
  // SortedLanes::copy_to by vectors, ids gathered: scalar reads of the just-stored vectors stalled (40 % of
  // packet_with at k = 20, then the slot -> id mapping of the stored answer 3 % of an indoor registration).
  void copy_to(int* ids, float* d2, const int* original) const {
    const int k = Base::k_;
    const __m256i none = _mm256_set1_epi32(-1);
    for (int v = 0; v < V; ++v) {
      const __m256i slots = _mm256_load_si256(reinterpret_cast<const __m256i*>(Base::ids_) + v);
      const __m256i found = _mm256_cmpgt_epi32(slots, none);
      const __m256i id = _mm256_mask_i32gather_epi32(none, original, slots, found, 4);
      const __m256 d = _mm256_blendv_ps(_mm256_set1_ps(kInf), _mm256_load_ps(Base::d2_ + 8 * v), _mm256_castsi256_ps(found));
      const int lanes = k - 8 * v < 8 ? k - 8 * v : 8;
      store_first(ids + 8 * v, id, lanes);
      store_first(reinterpret_cast<int*>(d2 + 8 * v), _mm256_castps_si256(d), lanes);
    }
  }

 private:
  // The first `lanes` (1..8) of v to p, by whole stores: AVX2's masked stores cost more than the gather.
  static void store_first(int* p, __m256i v, int lanes) {
    if (lanes == 8) return _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);
    __m128i part = _mm256_castsi256_si128(v);
    if (lanes >= 4) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(p), part);
      part = _mm256_extracti128_si256(v, 1);
      p += 4, lanes -= 4;
    }
    if (lanes >= 2) {
      _mm_storel_epi64(reinterpret_cast<__m128i*>(p), part);
      part = _mm_srli_si128(part, 8);
      p += 2, lanes -= 2;
    }
    if (lanes == 1) *p = _mm_cvtsi128_si32(part);
  }
};
#endif

#if defined(__SSE2__)
// 8 float lanes of a packet: one AVX register in the AVX2 copy, two SSE registers in the baseline. Lane-wise
// IEEE operations, so both copies compute the same bits. Masks are 8-bit lane sets (bit l: lane l).
#if defined(__AVX2__)
struct F8 {
  __m256 v;
  static F8 load(const float* p) { return {_mm256_load_ps(p)}; }  // 32-byte aligned
  static F8 loadu(const float* p) { return {_mm256_loadu_ps(p)}; }
  static F8 all(float x) { return {_mm256_set1_ps(x)}; }
  void store(float* p) const { _mm256_store_ps(p, v); }
  F8 operator+(const F8& o) const { return {_mm256_add_ps(v, o.v)}; }
  F8 operator-(const F8& o) const { return {_mm256_sub_ps(v, o.v)}; }
  F8 operator*(const F8& o) const { return {_mm256_mul_ps(v, o.v)}; }
};
inline F8 max(const F8& a, const F8& b) { return {_mm256_max_ps(a.v, b.v)}; }
inline unsigned less(const F8& a, const F8& b) {
  return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)));
}
inline unsigned less_equal(const F8& a, const F8& b) {
  return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)));
}
// Lanes in m from a, the others from b.
inline F8 select(unsigned m, const F8& a, const F8& b) {
  const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256i in = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(m)), bit), bit);
  return {_mm256_blendv_ps(b.v, a.v, _mm256_castsi256_ps(in))};
}
#else
struct F8 {
  __m128 lo, hi;
  static F8 load(const float* p) { return {_mm_load_ps(p), _mm_load_ps(p + 4)}; }  // 16-byte aligned
  static F8 loadu(const float* p) { return {_mm_loadu_ps(p), _mm_loadu_ps(p + 4)}; }
  static F8 all(float x) { return {_mm_set1_ps(x), _mm_set1_ps(x)}; }
  void store(float* p) const { _mm_store_ps(p, lo), _mm_store_ps(p + 4, hi); }
  F8 operator+(const F8& o) const { return {_mm_add_ps(lo, o.lo), _mm_add_ps(hi, o.hi)}; }
  F8 operator-(const F8& o) const { return {_mm_sub_ps(lo, o.lo), _mm_sub_ps(hi, o.hi)}; }
  F8 operator*(const F8& o) const { return {_mm_mul_ps(lo, o.lo), _mm_mul_ps(hi, o.hi)}; }
};
inline F8 max(const F8& a, const F8& b) { return {_mm_max_ps(a.lo, b.lo), _mm_max_ps(a.hi, b.hi)}; }
inline unsigned bits(__m128 lo, __m128 hi) {
  return static_cast<unsigned>(_mm_movemask_ps(lo) | (_mm_movemask_ps(hi) << 4));
}
inline unsigned less(const F8& a, const F8& b) { return bits(_mm_cmplt_ps(a.lo, b.lo), _mm_cmplt_ps(a.hi, b.hi)); }
inline unsigned less_equal(const F8& a, const F8& b) {
  return bits(_mm_cmple_ps(a.lo, b.lo), _mm_cmple_ps(a.hi, b.hi));
}
// Lanes in m from a, the others from b.
inline F8 select(unsigned m, const F8& a, const F8& b) {
  auto pick = [](unsigned m4, __m128 x, __m128 y) {
    const __m128i bit = _mm_setr_epi32(1, 2, 4, 8);
    const __m128 in = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(static_cast<int>(m4)), bit), bit));
    return _mm_or_ps(_mm_and_ps(in, x), _mm_andnot_ps(in, y));
  };
  return {pick(m & 15u, a.lo, b.lo), pick((m >> 4) & 15u, a.hi, b.hi)};
}
#endif
#endif

// A search over the flat tree (member functions so the walk reads as one piece).
struct Walker : TreeView {
  explicit Walker(const TreeView& t) : TreeView(t) {}

  template <class Result>
  void search(const float* q, Result& result) const {
    if (node_count == 0) return;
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
    const Node& n = nodes[at];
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
  // Up to 8 queries walking together, one F8 per quantity: per lane its coordinates, its incremental
  // distance to the current cell (per-dimension offsets as in walk), its bound and its result.
  template <class Result>
  struct Packet {
    static constexpr int kLanes = 8;
    alignas(32) float q[3][kLanes];
    alignas(32) float off[3][kLanes];
    alignas(32) float worst[kLanes];
    Result* result[kLanes];
    const float* query[kLanes];
  };

  // One node for the lanes in `active` (bit l: lane l), whose distances to the node's cell are `mind`.
  // Each lane prunes on its own bound exactly as walk does; the two children go in the order most lanes
  // prefer (a lane whose near child comes second only sees a looser bound there, never a wrong answer).
  template <class Result>
  void walk_packet(Packet<Result>& p, int at, const F8& mind, unsigned active) const {
    const Node& n = nodes[at];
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
    const F8 qd = F8::load(p.q[dim]);
    const F8 d1 = qd - F8::all(n.lo), d2 = qd - F8::all(n.hi);
    const unsigned left_near = less(d1 + d2, F8::all(0.f));
    const bool left_first = 2 * lanes(left_near & active) >= lanes(active);
    visit_child(p, n, at, dim, mind, active, left_near, d1, d2, left_first);
    visit_child(p, n, at, dim, mind, active, left_near, d1, d2, !left_first);
  }

  // The left (at + 1) or right (n.b) child of node n for the lanes still within their bound of its cell: lanes
  // on its side keep their offset along dim, the others take the distance to the split (walk's `cut`).
  template <class Result>
  void visit_child(Packet<Result>& p, const Node& n, int at, int dim, const F8& mind, unsigned active,
                   unsigned left_near, const F8& d1, const F8& d2, bool left) const {
    const unsigned near = left ? left_near : ~left_near;
    const F8 old = F8::load(p.off[dim]);
    const F8 cut = left ? d1 * d1 : d2 * d2;
    const F8 off = select(near, old, cut);
    const F8 child_mind = mind + (off - old);  // walk's mind + (cut - old); + 0 if kept
    off.store(p.off[dim]);
    const unsigned reach = less_equal(child_mind, F8::load(p.worst));
    if ((active & reach) != 0) walk_packet(p, left ? at + 1 : n.b, child_mind, active & reach);
    old.store(p.off[dim]);
  }

  // Leaf's points' box: lo x, y, z, hi x, y, z.
  const float* box_of(const Node& leaf) const {
    int at;
    __builtin_memcpy(&at, &leaf.lo, sizeof at);
    return leaf_box + at;
  }

  // The lanes whose bound reaches the box of leaf n's points (tighter than its cell: ~40 % of the leaves a
  // study iteration's walk reaches are not). A box's distance never exceeds its points' (same float operations
  // on smaller gaps), so a lane skips no point its bound would take.
  template <class Result>
  unsigned near_box(const Packet<Result>& p, const Node& n) const {
    const float* b = box_of(n);
    F8 sum = F8::all(0.f);
    for (int d = 0; d < 3; ++d) {
      const F8 qd = F8::load(p.q[d]);
      const F8 g = max(max(F8::all(b[d]) - qd, qd - F8::all(b[3 + d])), F8::all(0.f));
      sum = d == 0 ? g * g : sum + g * g;
    }
    return less(sum, F8::load(p.worst));
  }

  // Number of lanes in an 8-lane mask (no popcnt instruction in the x86-64 baseline).
  static int lanes(unsigned m) {
    m = m - ((m >> 1) & 0x55u);
    m = (m & 0x33u) + ((m >> 2) & 0x33u);
    return static_cast<int>((m + (m >> 4)) & 0x0fu);
  }

  // Starts the packet at the root with each lane's distance to the bounding box (as search does).
  template <class Result>
  void search_packet(Packet<Result>& p, int count) const {
    if (node_count == 0 || count == 0) return;
    alignas(32) float mind[Packet<Result>::kLanes] = {};
    for (int l = 0; l < count; ++l)
      for (int d = 0; d < 3; ++d) {
        const float qd = p.q[d][l];
        const float o = qd < lo[d] ? qd - lo[d] : qd > hi[d] ? qd - hi[d] : 0.f;
        p.off[d][l] = o * o;
        mind[l] += p.off[d][l];
      }
    walk_packet(p, 0, F8::load(mind), (1u << count) - 1);
  }
#endif

  // Offers the points of slots [begin, end) closer than the current k-th: distances of up to 64 points in
  // SIMD, 8 at a time, one bit mask of those below the bound at entry, then only those (offer: a no-op for one
  // the shrinking bound has passed). One branch per 64 points instead of one per 8: those mispredicted.
  template <class Result>
  void scan(const float* q, int begin, int end, Result& result) const {
#if defined(__SSE2__)
    const F8 qx = F8::all(q[0]), qy = F8::all(q[1]), qz = F8::all(q[2]);
    // Distances of the 8 points from slot j into out, (dx^2 + dy^2) + dz^2 as the scalar formula; the lanes below
    // bound as bits.
    auto block = [&](int j, float bound, float* out) {
      const F8 dx = F8::loadu(x + j) - qx, dy = F8::loadu(y + j) - qy, dz = F8::loadu(z + j) - qz;
      const F8 d = dx * dx + dy * dy + dz * dz;
      d.store(out);
      return less(d, F8::all(bound));
    };
    constexpr int kChunk = 64;
    alignas(32) float d[kChunk];
    for (int c0 = begin; c0 < end; c0 += kChunk) {
      const int n = (end - c0 < kChunk ? end - c0 : kChunk);
      const float bound = result.worstDist();
      uint64_t mask = 0;
      for (int j = 0; j < n; j += kBlock) mask |= uint64_t{block(c0 + j, bound, d + j)} << j;
      if (n < kChunk) mask &= (uint64_t{1} << n) - 1;  // the next leaf's points follow
      for (; mask != 0; mask &= mask - 1) {
        const int u = __builtin_ctzll(mask);
        result.offer(d[u], c0 + u);
      }
    }
#else
    for (int j = begin; j < end; ++j) {
      const float dx = x[j] - q[0], dy = y[j] - q[1], dz = z[j] - q[2];
      result.offer(dx * dx + dy * dy + dz * dz, j);
    }
#endif
  }
};

// The k best of a search from `bound` into ids/d2 as the caller's ids (`original` maps slots; an empty slot
// gives -1 and +inf): SimdKnn where it applies, else BoundedKnn.
template <class Search>
void k_best(int k, int* ids, float* d2, float bound, const int* original, Search&& search) {
#if defined(__SSE2__)
  if (k <= 4) {
    SimdKnn4 result;
    result.reset(k, bound);
    search(result);
    result.copy_to(ids, d2, original);
    return;
  }
  if (k <= SimdKnn::kMax) {
    SimdKnn result(k, bound);
    search(result);
    result.copy_to(ids, d2, original);
    return;
  }
#endif
  BoundedKnn result(k, ids, d2, bound);
  search(result);
  for (int j = 0; j < k; ++j) {
    if (ids[j] < 0) d2[j] = kInf;
    else ids[j] = original[ids[j]];
  }
}

#if defined(__SSE2__)
// Lane l of packet p searches from query q (x, y, z) into `result`, bounded by `bound` (0: idle lane).
template <class R>
void set_lane(Walker::Packet<R>& p, int l, const float* q, R& result, int k, float bound) {
  for (int d = 0; d < 3; ++d) p.q[d][l] = q[d];
  p.query[l] = q;
  result.reset(k, bound);
  p.result[l] = &result;
  p.worst[l] = result.worstDist();
}

// knn_packet's search with result type R.
template <class R>
void packet_with(const TreeView& tree, int count, const float* const* queries, int k, int* const* ids,
                 float* const* dists2, const float* max_dist2, float* const* xyz) {
  const Walker w(tree);
  Walker::Packet<R> p;
  R results[Walker::Packet<R>::kLanes];
  for (int l = 0; l < Walker::Packet<R>::kLanes; ++l)  // idle lanes: a copy of lane 0, never active
    set_lane(p, l, queries[l < count ? l : 0], results[l], k, l < count ? max_dist2[l] : 0.f);
  w.search_packet(p, count);
  for (int l = 0; l < count; ++l) {
    p.result[l]->copy_to(ids[l], dists2[l], w.original);
    if (xyz != nullptr)  // from the slots just scanned, still in cache
      for (int j = 0; j < k; ++j) {
        const int s = p.result[l]->slot(j);
        const int at = s < 0 ? 0 : s;
        xyz[l][j] = s < 0 ? kInf : w.x[at];
        xyz[l][k + j] = s < 0 ? kInf : w.y[at];
        xyz[l][2 * k + j] = s < 0 ? kInf : w.z[at];
      }
  }
}

// The bound that a nearby query's answer `seed` (k slots) gives query q: KdTree::bound_of on slots (the same
// floats), the k points' farthest from q, at most cap; cap if the seed found fewer than k.
template <class R>
float bound_from(const Walker& w, const R& seed, int k, const float* q, float cap) {
  float worst = 0;
  for (int j = 0; j < k; ++j) {
    const int s = seed.slot(j);
    if (s < 0) return cap;
    const float dx = w.x[s] - q[0], dy = w.y[s] - q[1], dz = w.z[s] - q[2];
    const float d = dx * dx + (dy * dy + dz * dz);  // Eigen's squaredNorm order, as in bound_of
    worst = worst < d ? d : worst;
  }
  const float b = bound_covering(worst);
  return b < cap ? b : cap;
}

// knn_all with result type R: the tree's points as queries, a packet at a time in slot (leaf) order, so a
// packet's queries are neighbours of the last packet's; the answer of the nearest of those bounds each search
// from the start (offers per query at k = 20: 42 -> 36 against the last query's). The last packet's lists
// stay in place as the seeds: their slots index the coordinates the walk just read.
template <class R>
void all_with(const TreeView& tree, int k, int* ids, float* dists2, float max_dist2) {
  constexpr int kLanes = Walker::Packet<R>::kLanes;
  const Walker w(tree);
  Walker::Packet<R> p;
  R lists[2][kLanes];
  float q[kLanes][3];
  int seeds = 0;  // queries in the packet before: slots s - kLanes, ...
  for (int s = 0, b = 0; s < tree.size; s += kLanes, b ^= 1) {
    const int count = tree.size - s < kLanes ? tree.size - s : kLanes;
    R* res = lists[b];
    const R* last = lists[b ^ 1];
    for (int l = 0; l < kLanes; ++l) {
      const int src = s + (l < count ? l : 0);  // idle lanes: a copy of lane 0, never active
      q[l][0] = w.x[src], q[l][1] = w.y[src], q[l][2] = w.z[src];
      float bound = 0.f;
      if (l < count) {
        int nearest = 0;
        float nearest_d2 = kInf;
        for (int j = 0; j < seeds; ++j) {
          const int t = s - kLanes + j;
          const float dx = w.x[t] - q[l][0], dy = w.y[t] - q[l][1], dz = w.z[t] - q[l][2];
          const float d2 = dx * dx + dy * dy + dz * dz;
          if (d2 < nearest_d2) nearest_d2 = d2, nearest = j;
        }
        bound = seeds > 0 ? bound_from(w, last[nearest], k, q[l], max_dist2) : max_dist2;
      }
      set_lane(p, l, q[l], res[l], k, bound);
    }
    w.search_packet(p, count);
    for (int l = 0; l < count; ++l) {
      const long row = static_cast<long>(w.original[s + l]) * k;
      res[l].copy_to(ids + row, dists2 + row, w.original);
    }
    seeds = count;
  }
}

template <class R>
struct Tag {
  using type = R;
};

// Calls f(Tag<R>{}) with this copy's k-best list type for k in [1, 32].
template <class F>
void with_list(int k, F&& f) {
#if defined(__AVX2__)
  if (k > 4) {  // one SSE vector holds k <= 4: nothing to gain below
    const int vectors = (k + 7) / 8;
    if (vectors == 1) return f(Tag<SimdKnn8<1>>{});
    if (vectors == 2) return f(Tag<SimdKnn8<2>>{});
    if (vectors == 3) return f(Tag<SimdKnn8<3>>{});
    return f(Tag<SimdKnn8<4>>{});
  }
#endif
  if (k <= 4) return f(Tag<SimdKnn4>{});
  return f(Tag<SimdKnn>{});
}

bool knn_packet(const TreeView& tree, int count, const float* const* queries, int k, int* const* ids,
                float* const* dists2, const float* max_dist2, float* const* xyz) {
  if (k <= 0 || k > SimdKnn::kMax || tree.node_count == 0) return false;
  with_list(k, [&](auto tag) {
    packet_with<typename decltype(tag)::type>(tree, count, queries, k, ids, dists2, max_dist2, xyz);
  });
  return true;
}

bool knn_all(const TreeView& tree, int k, int* ids, float* dists2, float max_dist2) {
  if (k <= 0 || k > SimdKnn::kMax || tree.node_count == 0) return false;
  with_list(k, [&](auto tag) { all_with<typename decltype(tag)::type>(tree, k, ids, dists2, max_dist2); });
  return true;
}
#else
bool knn_packet(const TreeView&, int, const float* const*, int, int* const*, float* const*, const float*,
                float* const*) {
  return false;
}
bool knn_all(const TreeView&, int, int*, float*, float) { return false; }
#endif

}  // namespace robicp::detail::ROBICP_ISA
