#pragma once
// The walk of the flat tree, in namespace ROBICP_ISA (search_kernels.hpp), for one query or a packet of up to 8.
// Same walk as nanoflann's searchLevel (incremental distance to the cell, nearer child first, strict offers
// against the current k-th), so the same answers, without the adaptor's indirections.
#include <stdint.h>

#include "flat_tree.hpp"
#include "simd_lanes.hpp"

namespace robicp::detail::ROBICP_ISA {

constexpr int kBlock = 8;  // points scanned at once in a leaf

// Up to 8 queries walking together, one Float8 per quantity: per lane its coordinates, its incremental distance
// to the current cell (per-dimension offsets as in TreeWalk::walk), its bound and its list.
template <class List>
struct Packet {
  static constexpr int kLanes = 8;
  alignas(32) float q[3][kLanes];
  alignas(32) float off[3][kLanes];
  alignas(32) float worst[kLanes];
  List* list[kLanes];
  const float* query[kLanes];
};

// Lane l of packet p searches from query q into `list`, bounded by `bound` (0: an idle lane).
template <class List>
void set_lane(Packet<List>& p, int l, const float* q, List& list, int k, float bound) {
  for (int d = 0; d < 3; ++d) p.q[d][l] = q[d];
  p.query[l] = q;
  list.reset(k, bound);
  p.list[l] = &list;
  p.worst[l] = list.worst();
}

struct TreeWalk : FlatTree {
  explicit TreeWalk(const FlatTree& t) : FlatTree(t) {}

  // Offers `list` the points of the leaves whose cells q's bound reaches.
  template <class List>
  void search(const float* q, List& list) const {
    if (node_count == 0) return;
    float off[3], mind = 0;
    for (int d = 0; d < 3; ++d) {
      const float o = q[d] < lo[d] ? q[d] - lo[d] : q[d] > hi[d] ? q[d] - hi[d] : 0.f;
      off[d] = o * o;
      mind += off[d];
    }
    walk(q, 0, mind, off, list);
  }

  // search for the packet's first `count` lanes, each with its own distance to the bounding box.
  template <class List>
  void search(Packet<List>& p, int count) const {
    if (node_count == 0 || count == 0) return;
    alignas(32) float mind[Packet<List>::kLanes] = {};
    for (int l = 0; l < count; ++l)
      for (int d = 0; d < 3; ++d) {
        const float qd = p.q[d][l];
        const float o = qd < lo[d] ? qd - lo[d] : qd > hi[d] ? qd - hi[d] : 0.f;
        p.off[d][l] = o * o;
        mind[l] += p.off[d][l];
      }
    walk(p, 0, Float8::load(mind), (1u << count) - 1);
  }

 private:
  template <class List>
  void walk(const float* q, int at, float mind, float* off, List& list) const {
    const Node& n = nodes[at];
    if (n.a < 0) return scan(q, -1 - n.a, n.b, list);
    const int dim = n.a;
    const float d1 = q[dim] - n.lo, d2 = q[dim] - n.hi;
    const bool left = d1 + d2 < 0;
    const float cut = left ? d2 * d2 : d1 * d1;
    walk(q, left ? at + 1 : n.b, mind, off, list);
    const float old = off[dim];
    mind += cut - old;
    if (mind <= list.worst()) {
      off[dim] = cut;
      walk(q, left ? n.b : at + 1, mind, off, list);
      off[dim] = old;
    }
  }

  // One node for the lanes in `active`, whose distances to the node's cell are `mind`. Each lane prunes on its
  // own bound exactly as walk does; the two children go in the order most lanes prefer (a lane whose near child
  // comes second only sees a looser bound there, never a wrong answer).
  template <class List>
  void walk(Packet<List>& p, int at, const Float8& mind, unsigned active) const {
    const Node& n = nodes[at];
    if (n.a < 0) {
      active &= near_box(p, n);
      for (unsigned m = active; m != 0; m &= m - 1) {
        const int l = __builtin_ctz(m);
        scan(p.query[l], -1 - n.a, n.b, *p.list[l]);
        p.worst[l] = p.list[l]->worst();
      }
      return;
    }
    const int dim = n.a;
    const Float8 qd = Float8::load(p.q[dim]);
    const Float8 d1 = qd - Float8::all(n.lo), d2 = qd - Float8::all(n.hi);
    const unsigned left_near = less(d1 + d2, Float8::all(0.f));
    const bool left_first = 2 * lane_count(left_near & active) >= lane_count(active);
    visit_child(p, n, at, dim, mind, active, left_near, d1, d2, left_first);
    visit_child(p, n, at, dim, mind, active, left_near, d1, d2, !left_first);
  }

  // The left (at + 1) or right (n.b) child of node n for the lanes still within their bound of its cell: lanes on
  // its side keep their offset along dim, the others take the distance to the split (walk's `cut`).
  template <class List>
  void visit_child(Packet<List>& p, const Node& n, int at, int dim, const Float8& mind, unsigned active,
                   unsigned left_near, const Float8& d1, const Float8& d2, bool left) const {
    const unsigned near = left ? left_near : ~left_near;
    const Float8 old = Float8::load(p.off[dim]);
    const Float8 cut = left ? d1 * d1 : d2 * d2;
    const Float8 off = select(near, old, cut);
    const Float8 child_mind = mind + (off - old);  // walk's mind + (cut - old); + 0 if kept
    off.store(p.off[dim]);
    const unsigned reach = less_equal(child_mind, Float8::load(p.worst));
    if ((active & reach) != 0) walk(p, left ? at + 1 : n.b, child_mind, active & reach);
    old.store(p.off[dim]);
  }

  // The lanes whose bound reaches the box of leaf n's points, which is tighter than its cell. A box's distance
  // never exceeds its points' (same float operations on smaller gaps), so a lane skips no point it would take.
  template <class List>
  unsigned near_box(const Packet<List>& p, const Node& n) const {
    int at;  // the box's position, stored as an int's bits in the leaf's (unused) lo
    __builtin_memcpy(&at, &n.lo, sizeof at);
    const float* b = leaf_box + at;
    Float8 sum = Float8::all(0.f);
    for (int d = 0; d < 3; ++d) {
      const Float8 qd = Float8::load(p.q[d]);
      const Float8 g = max(max(Float8::all(b[d]) - qd, qd - Float8::all(b[3 + d])), Float8::all(0.f));
      sum = d == 0 ? g * g : sum + g * g;
    }
    return less(sum, Float8::load(p.worst));
  }

  // Offers the points of slots [begin, end) closer than the current k-th: distances of up to 64 points, 8 at a
  // time, one bit mask of those below the bound at entry, then only those (an offer the shrinking bound has
  // passed changes nothing). One branch per 64 points instead of one per 8, which mispredicts.
  template <class List>
  void scan(const float* q, int begin, int end, List& list) const {
    const Float8 qx = Float8::all(q[0]), qy = Float8::all(q[1]), qz = Float8::all(q[2]);
    constexpr int kChunk = 64;
    alignas(32) float d[kChunk];
    for (int c0 = begin; c0 < end; c0 += kChunk) {
      const int n = (end - c0 < kChunk ? end - c0 : kChunk);
      const Float8 bound = Float8::all(list.worst());
      uint64_t mask = 0;
      for (int j = 0; j < n; j += kBlock) {
        const int s = c0 + j;
        const Float8 dx = Float8::loadu(x + s) - qx, dy = Float8::loadu(y + s) - qy, dz = Float8::loadu(z + s) - qz;
        const Float8 dist = dx * dx + dy * dy + dz * dz;  // (dx^2 + dy^2) + dz^2, as the scalar formula
        dist.store(d + j);
        mask |= uint64_t{less(dist, bound)} << j;
      }
      if (n < kChunk) mask &= (uint64_t{1} << n) - 1;  // the next leaf's points follow
      for (; mask != 0; mask &= mask - 1) {
        const int u = __builtin_ctzll(mask);
        list.offer(d[u], c0 + u);
      }
    }
  }
};

}  // namespace robicp::detail::ROBICP_ISA
