#include "flat_tree_storage.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <nanoflann.hpp>

namespace robicp::detail {

namespace {
constexpr int kPadding = 8;  // a whole leaf-scan block (tree_walk.hpp's kBlock) past the last slot

// nanoflann's dataset interface over a 3 x N column-major float matrix.
struct CloudAdaptor {
  const Matrix3Xf& pts;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(pts.cols()); }
  float kdtree_get_pt(size_t i, size_t d) const { return pts(static_cast<Index>(d), static_cast<Index>(i)); }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using NanoTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor, float, int>,
                                                     CloudAdaptor, 3, int>;

// The one place that reads nanoflann's tree layout: its slot order into `original` and its nodes, depth first,
// into `nodes` (FlatTree::Node; a leaf's lo is filled by add_leaf_boxes).
void copy_nanoflann_tree(const NanoTree& tree, std::vector<int>& original, std::vector<FlatTree::Node>& nodes) {
  original.assign(tree.vAcc.begin(), tree.vAcc.end());
  struct Pending {
    const NanoTree::Node* node;
    int parent;  // the node whose second child this is, or -1
  };
  std::vector<Pending> stack{{tree.root_node, -1}};
  while (!stack.empty()) {
    const Pending next = stack.back();
    stack.pop_back();
    const int me = static_cast<int>(nodes.size());
    if (next.parent >= 0) nodes[static_cast<size_t>(next.parent)].b = me;
    const NanoTree::Node& n = *next.node;
    if (n.child1 == nullptr && n.child2 == nullptr) {
      nodes.push_back({0, 0, -1 - static_cast<int>(n.node_type.lr.left), static_cast<int>(n.node_type.lr.right)});
      continue;
    }
    nodes.push_back({n.node_type.sub.divlow, n.node_type.sub.divhigh, n.node_type.sub.divfeat, -1});
    stack.push_back({n.child2, me});
    stack.push_back({n.child1, -1});
  }
}

// Each leaf's points' box, in node order; its position goes, as an int's bits, in the leaf's lo (unused).
void add_leaf_boxes(FlatTreeStorage& t) {
  for (FlatTree::Node& node : t.nodes) {
    if (node.a >= 0) continue;
    const int begin = -1 - node.a, end = node.b;
    const int at = static_cast<int>(t.leaf_box.size());
    std::memcpy(&node.lo, &at, sizeof at);
    float b[6] = {t.x[begin], t.y[begin], t.z[begin], t.x[begin], t.y[begin], t.z[begin]};
    for (int j = begin; j < end; ++j) {
      const float c[3] = {t.x[j], t.y[j], t.z[j]};
      for (int d = 0; d < 3; ++d) b[d] = std::min(b[d], c[d]), b[3 + d] = std::max(b[3 + d], c[d]);
    }
    t.leaf_box.insert(t.leaf_box.end(), b, b + 6);
  }
}
}  // namespace

FlatTreeStorage::FlatTreeStorage(const Matrix3Xf& pts, int leaf_size) {
  const size_t n = static_cast<size_t>(pts.cols());
  if (n > 0) {
    CloudAdaptor adaptor{pts};
    // Built once, here: without the flag the constructor builds it too.
    NanoTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(
                                  static_cast<size_t>(leaf_size), nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex));
    tree.buildIndex();
    copy_nanoflann_tree(tree, original, nodes);
  }
  for (std::vector<float>* row : {&x, &y, &z}) row->assign(n + kPadding, std::numeric_limits<float>::quiet_NaN());
  for (size_t j = 0; j < n; ++j) {
    const auto p = pts.col(original[j]);
    x[j] = p.x(), y[j] = p.y(), z[j] = p.z();
  }
  add_leaf_boxes(*this);
  if (n > 0) {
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

}  // namespace robicp::detail
