#include "robicp/matching/kdtree.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <nanoflann.hpp>

#define ROBICP_ISA sse2
#include "tree_search.hpp"
#undef ROBICP_ISA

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

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor, float, int>,
                                                 CloudAdaptor, 3, int>;
using detail::TreeView;
namespace baseline = detail::sse2;

std::atomic<bool> g_avx2_allowed{true};

// Whether the packet searches run their AVX2 copy (kdtree_avx2.cpp): where the CPU has it and it is allowed.
bool use_avx2() {
#if defined(ROBICP_KDTREE_AVX2)
  static const bool has_avx2 = [] {
    __builtin_cpu_init();  // in case the first search runs in a static initializer
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has_avx2 && g_avx2_allowed.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

bool packet_search(const TreeView& tree, int count, const float* const* queries, int k, int* const* ids,
                   float* const* dists2, const float* max_dist2, float* const* xyz) {
#if defined(ROBICP_KDTREE_AVX2)
  if (use_avx2()) return detail::avx2::knn_packet(tree, count, queries, k, ids, dists2, max_dist2, xyz);
#endif
  return baseline::knn_packet(tree, count, queries, k, ids, dists2, max_dist2, xyz);
}

bool all_search(const TreeView& tree, int k, int* ids, float* dists2, float max_dist2) {
#if defined(ROBICP_KDTREE_AVX2)
  if (use_avx2()) return detail::avx2::knn_all(tree, k, ids, dists2, max_dist2);
#endif
  return baseline::knn_all(tree, k, ids, dists2, max_dist2);
}
}  // namespace

void KdTree::allow_avx2(bool allowed) { g_avx2_allowed = allowed; }

// nanoflann builds the tree; searches (tree_search.hpp) walk a compact copy of it, a TreeView, and map its slots
// back to the caller's ids as they write their answers.
struct KdTree::Impl {
  using Node = TreeView::Node;
  std::vector<int> original;   // slot -> caller's id
  std::vector<Node> nodes;
  std::vector<float> x, y, z;  // coordinates by slot, padded with NaN to a whole block past the end
  std::vector<float> leaf_box;  // per leaf, in node order: its points' lo x, y, z, hi x, y, z
  TreeView view;

  Impl(const Matrix3Xf& pts, int leaf) {
    CloudAdaptor adaptor{pts};
    Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(leaf)));
    tree.buildIndex();
    original.assign(tree.vAcc.begin(), tree.vAcc.end());
    const size_t n = original.size();
    for (std::vector<float>* row : {&x, &y, &z})
      row->assign(n + baseline::kBlock, std::numeric_limits<float>::quiet_NaN());
    for (size_t j = 0; j < n; ++j) {
      const auto p = pts.col(original[j]);
      x[j] = p.x();
      y[j] = p.y();
      z[j] = p.z();
    }
    if (n > 0) {
      copy_node(tree.root_node);
      const Eigen::Vector3f lo = pts.rowwise().minCoeff(), hi = pts.rowwise().maxCoeff();
      for (int d = 0; d < 3; ++d) view.lo[d] = lo[d], view.hi[d] = hi[d];
    }
    view.nodes = nodes.data();
    view.node_count = static_cast<int>(nodes.size());
    view.size = static_cast<int>(n);
    view.x = x.data(), view.y = y.data(), view.z = z.data();
    view.leaf_box = leaf_box.data();
    view.original = original.data();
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
};

KdTree::KdTree(Matrix3Xf points, int leaf_size) : points_(std::move(points)) {
  impl_ = std::make_unique<Impl>(points_, std::max(1, leaf_size));
}

KdTree::~KdTree() = default;

// Neighbours found (the others are -1).
static int found(int k, const int* ids) {
  return static_cast<int>(std::count_if(ids, ids + k, [](int id) { return id >= 0; }));
}

int KdTree::knn(const float* q, int k, int* ids, float* d2, float max_dist2) const {
  if (k <= 0) return 0;
  if (size() == 0) {
    std::fill_n(ids, k, -1);
    std::fill_n(d2, k, std::numeric_limits<float>::infinity());
    return 0;
  }
  const baseline::Walker walker(impl_->view);
  baseline::k_best(k, ids, d2, max_dist2, impl_->view.original, [&](auto& result) { walker.search(q, result); });
  return found(k, ids);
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
  const baseline::Walker walker(impl_->view);
  baseline::k_best(k, ids, d2, bound_of(q, valid, k, max_dist2), impl_->view.original,
                   [&](auto& result) { walker.search(q, result); });
  return found(k, ids);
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
  if (size() > 0) {
    if (packet_search(impl_->view, count, queries, k, ids, dists2, max_dist2, xyz)) return;
  }
  for (int l = 0; l < count; ++l) {
    knn(queries[l], k, ids[l], dists2[l], max_dist2[l]);
    if (xyz != nullptr)
      for (int j = 0; j < k; ++j)
        for (int d = 0; d < 3; ++d) xyz[l][d * k + j] = ids[l][j] < 0 ? kInf : points_(d, ids[l][j]);
  }
}

void KdTree::knn_all(int k, int* ids, float* dists2, float max_dist2) const {
  if (k <= 0 || all_search(impl_->view, k, ids, dists2, max_dist2)) return;
  for (Index i = 0; i < size(); ++i)  // k > 32: one search per point
    knn(points_.col(i).data(), k, ids + i * k, dists2 + i * k, max_dist2);
}

}  // namespace robicp
