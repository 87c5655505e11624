#pragma once
// The kd-tree as its searches read it (flat_tree_storage.cpp converts nanoflann's into it): nodes in depth-first
// order (the first child follows its parent) of 16 bytes, points in leaf order ("slots") as x, y, z arrays padded
// with NaN to a whole block of 8, and each leaf's points' box. Plain pointers and no library types: both copies
// of the search (search_kernels.hpp) read it.
namespace robicp::detail {

struct FlatTree {
  struct Node {
    float lo, hi;  // the children's extents along dim: left child <= lo, right child >= hi
    int a, b;      // internal: a = dim, b = index of the second child; leaf: a = -1 - begin, b = end
  };
  const Node* nodes = nullptr;
  int node_count = 0;
  int size = 0;  // points
  const float *x = nullptr, *y = nullptr, *z = nullptr;  // coordinates by slot
  const float* leaf_box = nullptr;  // per leaf, in node order: its points' lo x, y, z, hi x, y, z
  const int* original = nullptr;    // slot -> the caller's id
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // bounding box
};

// A search bound just above squared distance d2 (float rounding margin): KdTree::bound_covering.
inline float bound_covering(float d2) { return d2 * (1 + 1e-5f) + __FLT_MIN__; }

// The searches of one instruction-set copy (KdTree picks one at run time: kdtree.cpp's kernels()). Answers are
// the caller's ids, -1 and +inf for an empty slot. knn_packet and knn_all return false where k is out of the
// SIMD lists' range (k < 1 or > 32) or the tree is empty.
struct SearchKernels {
  // The k nearest of q within squared distance bound (k >= 1, tree not empty).
  void (*knn)(const FlatTree& tree, const float* q, int k, int* ids, float* dists2, float bound);
  // Up to 8 queries walked together (KdTree::knn_packet).
  bool (*knn_packet)(const FlatTree& tree, int count, const float* const* queries, int k, int* const* ids,
                     float* const* dists2, const float* max_dist2, float* const* xyz);
  // The points in slots [begin, end) of the tree as queries, k per point in the caller's order (KdTree::knn_all).
  bool (*knn_all)(const FlatTree& tree, int k, int* ids, float* dists2, float max_dist2, int begin, int end);
};

namespace baseline {
extern const SearchKernels kKernels;
}
namespace avx2 {
extern const SearchKernels kKernels;
}

}  // namespace robicp::detail
