#pragma once
// The kNN of every point of the tree among its own points (KdTree::knn_all), in namespace ROBICP_ISA
// (search_kernels.hpp). The points go as queries a packet at a time in slot (leaf) order, so a packet's queries
// are neighbours of the packet before; the answer of the nearest of those bounds each search from the start.
#include "tree_walk.hpp"

namespace robicp::detail::ROBICP_ISA {

// The bound that a nearby query's list `seed` (k slots) gives query q: KdTree::bound_of on slots (the same
// floats), the k points' farthest from q, at most cap; cap if the seed found fewer than k.
template <class List>
float bound_from_seed(const TreeWalk& w, const List& seed, int k, const float* q, float cap) {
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

// Which of the `seeds` queries before slot s (slots s - kLanes, ...) is nearest to q.
inline int nearest_seed(const TreeWalk& w, int s, int seeds, int lanes, const float* q) {
  int nearest = 0;
  float nearest_d2 = __builtin_inff();
  for (int j = 0; j < seeds; ++j) {
    const int t = s - lanes + j;
    const float dx = w.x[t] - q[0], dy = w.y[t] - q[1], dz = w.z[t] - q[2];
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (d2 < nearest_d2) nearest_d2 = d2, nearest = j;
  }
  return nearest;
}

// The queries of slots [begin, end). The last packet's lists stay in place as the seeds: their slots index the
// coordinates the walk just read; the first packet has none.
template <class List>
void all_knn(const FlatTree& tree, int k, int* ids, float* dists2, float max_dist2, int begin, int end) {
  constexpr int kLanes = Packet<List>::kLanes;
  const TreeWalk w(tree);
  Packet<List> p;
  List lists[2][kLanes];
  float q[kLanes][3];
  int seeds = 0;  // queries in the packet before
  for (int s = begin, b = 0; s < end; s += kLanes, b ^= 1) {
    const int count = end - s < kLanes ? end - s : kLanes;
    List* now = lists[b];
    const List* before = lists[b ^ 1];
    for (int l = 0; l < kLanes; ++l) {
      const int src = s + (l < count ? l : 0);  // idle lanes: a copy of lane 0, never active
      q[l][0] = w.x[src], q[l][1] = w.y[src], q[l][2] = w.z[src];
      float bound = 0.f;
      if (l < count)
        bound = seeds > 0 ? bound_from_seed(w, before[nearest_seed(w, s, seeds, kLanes, q[l])], k, q[l], max_dist2)
                          : max_dist2;
      set_lane(p, l, q[l], now[l], k, bound);
    }
    w.search(p, count);
    for (int l = 0; l < count; ++l) {
      const long row = static_cast<long>(w.original[s + l]) * k;
      now[l].copy_to(ids + row, dists2 + row, w.original);
    }
    seeds = count;
  }
}

}  // namespace robicp::detail::ROBICP_ISA
