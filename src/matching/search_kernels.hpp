// The searches of one instruction-set copy (flat_tree.hpp's SearchKernels), compiled once per copy:
// search_baseline.cpp and search_avx2.cpp define ROBICP_ISA (the copy's namespace) and include this file, so the
// two copies never mix. Only the project's own code is in here, no std:: or Eigen templates: the linker could
// pick their out-of-line copies from the AVX2 object for baseline callers.
#ifndef ROBICP_ISA
#error "define ROBICP_ISA (the namespace of this copy) before including search_kernels.hpp"
#endif
#include "all_knn.hpp"
#include "k_best.hpp"
#include "tree_walk.hpp"

namespace robicp::detail::ROBICP_ISA {
namespace {

void knn(const FlatTree& tree, const float* q, int k, int* ids, float* dists2, float bound) {
  const TreeWalk walk(tree);
  if (k > kSimdMaxK) {
    ScalarKBest list(k, ids, dists2, bound);
    walk.search(q, list);
    return list.map_to_ids(tree.original);
  }
  with_simd_list(k, [&](auto type) {
    typename decltype(type)::type list;
    list.reset(k, bound);
    walk.search(q, list);
    list.copy_to(ids, dists2, tree.original);
  });
}

// The k neighbours' coordinates from the slots just scanned, still in cache: k x, then k y, then k z.
template <class List>
void write_coordinates(const TreeWalk& w, const List& list, int k, float* xyz) {
  for (int j = 0; j < k; ++j) {
    const int s = list.slot(j);
    const int at = s < 0 ? 0 : s;
    xyz[j] = s < 0 ? __builtin_inff() : w.x[at];
    xyz[k + j] = s < 0 ? __builtin_inff() : w.y[at];
    xyz[2 * k + j] = s < 0 ? __builtin_inff() : w.z[at];
  }
}

bool in_simd_range(const FlatTree& tree, int k) { return k >= 1 && k <= kSimdMaxK && tree.node_count > 0; }

bool knn_packet(const FlatTree& tree, int count, const float* const* queries, int k, int* const* ids,
                float* const* dists2, const float* max_dist2, float* const* xyz) {
  if (!in_simd_range(tree, k)) return false;
  with_simd_list(k, [&](auto type) {
    using List = typename decltype(type)::type;
    const TreeWalk w(tree);
    Packet<List> p;
    List lists[Packet<List>::kLanes];
    for (int l = 0; l < Packet<List>::kLanes; ++l)  // idle lanes: a copy of lane 0, never active
      set_lane(p, l, queries[l < count ? l : 0], lists[l], k, l < count ? max_dist2[l] : 0.f);
    w.search(p, count);
    for (int l = 0; l < count; ++l) {
      lists[l].copy_to(ids[l], dists2[l], w.original);
      if (xyz != nullptr) write_coordinates(w, lists[l], k, xyz[l]);
    }
  });
  return true;
}

bool knn_all(const FlatTree& tree, int k, int* ids, float* dists2, float max_dist2, int begin, int end) {
  if (!in_simd_range(tree, k)) return false;
  with_simd_list(k, [&](auto type) {
    all_knn<typename decltype(type)::type>(tree, k, ids, dists2, max_dist2, begin, end);
  });
  return true;
}

}  // namespace

const SearchKernels kKernels = {knn, knn_packet, knn_all};

}  // namespace robicp::detail::ROBICP_ISA
