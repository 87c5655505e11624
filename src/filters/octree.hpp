#pragma once
// An octree over a cloud's points, reduced to what the octree filters need: its non-empty leaves, in
// depth-first order. Same cells as libpointmatcher's utils/octree.h: the root is the cube around the points'
// bounding box (half-side: half the largest extent), and a node splits into 8 children by x, y, z above its
// centre (child bit 0 for x, 1 for y, 2 for z), until it holds at most `max_points` points or its side is at
// most `max_size`.
#include <cstddef>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp {

struct OctreeLeaves {
  std::vector<Index> ids;     // point indices, leaf after leaf; increasing within a leaf
  std::vector<size_t> begin;  // leaf l holds ids[begin[l] .. begin[l + 1])
  Index count() const { return static_cast<Index>(begin.size()) - 1; }
  size_t size(Index leaf) const { return begin[leaf + 1] - begin[leaf]; }
};

// Leaves of the octree of `points` (a node of coincident points is a leaf: it could never be split).
OctreeLeaves octree_leaves(const Matrix3Xf& points, size_t max_points, float max_size);

}  // namespace robicp
