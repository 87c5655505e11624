#pragma once
// The kd-tree as its searches read it (KdTree builds it from nanoflann's): nodes in depth-first order (the
// first child follows its parent) of 16 bytes, points in leaf order ("slots") as x, y, z arrays padded with
// NaN to a whole block of 8, and each leaf's points' box. Plain pointers: tree_search.hpp reads it from both
// its baseline and its AVX2 copy.
namespace robicp::detail {

struct TreeView {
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

// kNN of up to 8 queries walked together (KdTree::knn_packet), answers as the caller's ids (-1 and +inf for an
// empty slot); false if k is out of the packet search's range (k < 1 or > 32) or the tree is empty. One copy
// per instruction set.
// kNN of every point of the tree (KdTree::knn_all), k per point in the caller's order; false as knn_packet.
namespace sse2 {
bool knn_packet(const TreeView& tree, int count, const float* const* queries, int k, int* const* ids,
                float* const* dists2, const float* max_dist2, float* const* xyz);
bool knn_all(const TreeView& tree, int k, int* ids, float* dists2, float max_dist2);
}
namespace avx2 {
bool knn_packet(const TreeView& tree, int count, const float* const* queries, int k, int* const* ids,
                float* const* dists2, const float* max_dist2, float* const* xyz);
bool knn_all(const TreeView& tree, int k, int* ids, float* dists2, float max_dist2);
}

}  // namespace robicp::detail
