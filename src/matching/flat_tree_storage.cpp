#include "flat_tree_storage.hpp"

#include <algorithm>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <vector>

#include "util/parallel.hpp"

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

using BBox = NanoTree::BoundingBox;

// Built by buildIndex only (without the flag, the constructor builds the tree too).
nanoflann::KDTreeSingleIndexAdaptorParams unbuilt(size_t leaf_size) {
  return {leaf_size, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex};
}

// A node of the top levels, split as divideTree splits it; its children's boxes are kept here until the
// subtrees below are built.
struct TopNode {
  NanoTree::NodePtr node;
  BBox* box;  // this node's: its parent's left or right, or the root's
  BBox left, right;
};
struct Subtree {
  size_t left, right;
  BBox* box;
  NanoTree::NodePtr* slot;
};

void split_top(NanoTree& t, size_t left, size_t right, BBox& box, NanoTree::NodePtr* slot, int levels,
               std::deque<TopNode>& tops, std::vector<Subtree>& subtrees) {
  if (levels == 0 || right - left <= t.m_leaf_max_size) {
    subtrees.push_back({left, right, &box, slot});
    return;
  }
  TopNode& top = tops.emplace_back();
  top.node = *slot = t.pool.allocate<NanoTree::Node>();
  top.box = &box;
  NanoTree::Offset idx;
  NanoTree::Dimension cut;
  float cut_value;
  t.middleSplit_(t, left, right - left, idx, cut, cut_value, box);
  top.node->node_type.sub.divfeat = cut;
  top.left = top.right = box;
  top.left[cut].high = cut_value;
  top.right[cut].low = cut_value;
  split_top(t, left, left + idx, top.left, &top.node->child1, levels - 1, tops, subtrees);
  split_top(t, left + idx, right, top.right, &top.node->child2, levels - 1, tops, subtrees);
}

constexpr size_t kParallelBuildFrom = 8192;  // points; fewer: one thread is quicker

// nanoflann's buildIndex (1.4.2) with the subtrees below its top two levels built at once, each in a tree of
// its own (a tree's node pool is not thread-safe; `side` keeps their nodes): the same nodes and slot order.
void build(NanoTree& tree, const CloudAdaptor& adaptor, std::vector<std::unique_ptr<NanoTree>>& side) {
  const size_t n = adaptor.kdtree_get_point_count();
  if (n < kParallelBuildFrom || thread_budget() <= 1) return tree.buildIndex();
  tree.init_vind();
  tree.freeIndex(tree);
  tree.m_size_at_index_build = tree.m_size;
  tree.computeBoundingBox(tree.root_bbox);
  std::deque<TopNode> tops;
  std::vector<Subtree> subtrees;
  split_top(tree, 0, n, tree.root_bbox, &tree.root_node, 2, tops, subtrees);
  side.resize(subtrees.size());
  parallel_chunks(static_cast<Index>(subtrees.size()), [&](Index i) {
    const Subtree& sub = subtrees[static_cast<size_t>(i)];
    auto& slot = side[static_cast<size_t>(i)];
    slot = std::make_unique<NanoTree>(3, adaptor, unbuilt(tree.m_leaf_max_size));
    NanoTree& own = *slot;
    own.vAcc.resize(n);
    std::copy(tree.vAcc.begin() + sub.left, tree.vAcc.begin() + sub.right, own.vAcc.begin() + sub.left);
    *sub.slot = own.divideTree(own, sub.left, sub.right, *sub.box);
  });
  for (size_t i = 0; i < subtrees.size(); ++i)
    std::copy(side[i]->vAcc.begin() + subtrees[i].left, side[i]->vAcc.begin() + subtrees[i].right,
              tree.vAcc.begin() + subtrees[i].left);
  for (auto top = tops.rbegin(); top != tops.rend(); ++top) {  // children first: divideTree's last steps
    const int cut = top->node->node_type.sub.divfeat;
    top->node->node_type.sub.divlow = top->left[cut].high;
    top->node->node_type.sub.divhigh = top->right[cut].low;
    for (int d = 0; d < 3; ++d) {
      (*top->box)[d].low = std::min(top->left[d].low, top->right[d].low);
      (*top->box)[d].high = std::max(top->left[d].high, top->right[d].high);
    }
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
    NanoTree tree(3, adaptor, unbuilt(static_cast<size_t>(leaf_size)));
    std::vector<std::unique_ptr<NanoTree>> side;
    build(tree, adaptor, side);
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
