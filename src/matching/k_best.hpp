#pragma once
// The k-best lists a search fills, in namespace ROBICP_ISA (search_kernels.hpp). Every list keeps the k closest
// offers sorted, a new one after equal ones, so all give the same answers:
//   ScalarKBest   any k, writing into the caller's arrays;
//   SimdKBest     k <= kSimdMaxK in V vectors of lanes, inserted without branches.
// Both start from a bound (the max distance, or one that k known points are within, so the walk prunes from the
// first node) and hold slots; an answer maps them to the caller's ids.
#include "simd_lanes.hpp"

namespace robicp::detail::ROBICP_ISA {

constexpr int kSimdMaxK = 32;  // SimdKBest's largest k

class ScalarKBest {
 public:
  ScalarKBest(int k, int* ids, float* d2, float bound) : k_(k), ids_(ids), d2_(d2) {
    for (int j = 0; j < k_; ++j) ids_[j] = -1;
    for (int j = 0; j < k_; ++j) d2_[j] = bound;
  }
  // Inserts (dist, slot) if closer than the current k-th.
  void offer(float dist, int slot) {
    if (!(dist < worst())) return;
    int i = k_ - 1;
    for (; i > 0 && d2_[i - 1] > dist; --i) {
      d2_[i] = d2_[i - 1];
      ids_[i] = ids_[i - 1];
    }
    d2_[i] = dist;
    ids_[i] = slot;
  }
  float worst() const { return d2_[k_ - 1]; }
  // The slots as the caller's ids, in place; an empty slot gives -1 and +inf.
  void map_to_ids(const int* original) {
    for (int j = 0; j < k_; ++j) {
      if (ids_[j] < 0) d2_[j] = __builtin_inff();
      else ids_[j] = original[ids_[j]];
    }
  }

 private:
  int k_;
  int* ids_;
  float* d2_;
};

// Every lane takes min(own, max(left neighbour, new)): the sorted array shifted right from the first lane above
// the new distance, and the slots follow the same lane masks. No branch on where the new one goes, whose
// mispredictions cost more than the few vector operations.
template <class Lanes, int V>  // V vectors: k in (W (V - 1), W V], a constant so the insertion unrolls
class SimdKBest {
  static constexpr int W = Lanes::kWidth;

 public:
  void reset(int k, float bound) {
    k_ = k;
    for (int v = 0; v < V; ++v) {
      Lanes::store(d2_ + W * v, Lanes::all(bound));
      Lanes::store(slots_ + W * v, Lanes::all(-1));
    }
  }
  // No test against the k-th first: the insertion leaves the list as it is for a distance not below it (lanes
  // past k - 1 are never read), and costs less than the test's mispredictions.
  void offer(float dist, int slot) {
    using D = typename Lanes::D;
    using I = typename Lanes::I;
    const D d = Lanes::all(dist);
    const I new_slot = Lanes::all(slot);
    D carry = Lanes::zero_carry(d);  // lane 0's left: 0 <= any distance
    I carry_slot = Lanes::zero_carry(new_slot);
    for (int v = 0; v < V; ++v) {
      const D own = Lanes::load(d2_ + W * v);
      const I own_slot = Lanes::load(slots_ + W * v);
      const D left = Lanes::shifted(own, carry);
      const I left_slot = Lanes::shifted(own_slot, carry_slot);
      const I moves = Lanes::greater(own, d);     // lanes at or after the new one
      const I shifts = Lanes::greater(left, d);   // lanes after it
      Lanes::store(d2_ + W * v, Lanes::min(own, Lanes::max(left, d)));
      Lanes::store(slots_ + W * v, Lanes::select(moves, Lanes::select(shifts, left_slot, new_slot), own_slot));
      carry = Lanes::carry(own);
      carry_slot = Lanes::carry(own_slot);
    }
  }
  float worst() const { return d2_[k_ - 1]; }
  int slot(int j) const { return slots_[j]; }
  // The answer as the caller's ids (`original` maps slots); an empty slot gives -1 and +inf.
  void copy_to(int* ids, float* d2, const int* original) const {
    for (int v = 0; v < V; ++v) {
      const int lanes = k_ - W * v < W ? k_ - W * v : W;
      Lanes::write_answer(slots_ + W * v, d2_ + W * v, lanes, original, ids + W * v, d2 + W * v);
    }
  }

 private:
  int k_ = 0;
  alignas(32) float d2_[W * V];
  alignas(32) int slots_[W * V];
};

template <class List>
struct ListType {
  using type = List;
};

// Calls f(ListType<List>{}) with this copy's SIMD list for k in [1, 32]: with AVX2, one SSE vector up to k = 4
// and 8-lane vectors above; else 4-lane vectors (SSE or simd_lanes_portable.hpp).
template <class F>
void with_simd_list(int k, F&& f) {
#if defined(ROBICP_SIMD_AVX2)
  if (k <= 4) return f(ListType<SimdKBest<Lanes4, 1>>{});
  switch ((k + 7) / 8) {
    case 1: return f(ListType<SimdKBest<Lanes8, 1>>{});
    case 2: return f(ListType<SimdKBest<Lanes8, 2>>{});
    case 3: return f(ListType<SimdKBest<Lanes8, 3>>{});
    default: return f(ListType<SimdKBest<Lanes8, 4>>{});
  }
#else
  switch ((k + 3) / 4) {
    case 1: return f(ListType<SimdKBest<Lanes4, 1>>{});
    case 2: return f(ListType<SimdKBest<Lanes4, 2>>{});
    case 3: return f(ListType<SimdKBest<Lanes4, 3>>{});
    case 4: return f(ListType<SimdKBest<Lanes4, 4>>{});
    case 5: return f(ListType<SimdKBest<Lanes4, 5>>{});
    case 6: return f(ListType<SimdKBest<Lanes4, 6>>{});
    case 7: return f(ListType<SimdKBest<Lanes4, 7>>{});
    default: return f(ListType<SimdKBest<Lanes4, 8>>{});
  }
#endif
}

}  // namespace robicp::detail::ROBICP_ISA
