#include "robicp/matching/kdtree.hpp"

#include <algorithm>
#include <nanoflann.hpp>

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

// k-best result set whose bound starts at `bound`: the max distance, or a distance that k known points are
// within (so the search prunes from the first node).
class BoundedKnn {
 public:
  using DistanceType = float;
  using IndexType = int;
  BoundedKnn(int k, int* ids, float* d2, float bound) : k_(k), ids_(ids), d2_(d2) {
    std::fill(ids_, ids_ + k_, -1);
    std::fill(d2_, d2_ + k_, bound);
  }
  // Inserts (dist, id) keeping the k best sorted. The tree checks a leaf against the bound it had on
  // entering the leaf, so an offer may be worse than the current k-th.
  bool addPoint(float dist, int id) {
    if (dist > d2_[k_ - 1] || (dist == d2_[k_ - 1] && ids_[k_ - 1] != -1)) return true;
    int i = k_ - 1;
    for (; i > 0 && d2_[i - 1] > dist; --i) {
      d2_[i] = d2_[i - 1];
      ids_[i] = ids_[i - 1];
    }
    d2_[i] = dist;
    ids_[i] = id;
    return true;
  }
  float worstDist() const { return d2_[k_ - 1]; }
  bool full() const { return ids_[k_ - 1] != -1; }

 private:
  int k_;
  int* ids_;
  float* d2_;
};

// A bound just above the largest of the candidates' squared distances (float rounding margin), capped.
float candidate_bound(const Matrix3Xf& pts, const float* q, const int* cand, int n, float cap) {
  const Eigen::Map<const Eigen::Vector3f> qv(q);
  float worst = 0;
  for (int j = 0; j < n; ++j) {
    if (cand[j] < 0) return cap;  // fewer than k candidates: no bound
    worst = std::max(worst, (pts.col(cand[j]) - qv).squaredNorm());
  }
  return std::min(cap, worst * (1 + 1e-5f) + std::numeric_limits<float>::min());
}
}  // namespace

// The tree's points are stored in leaf order, so a leaf's points are contiguous in memory (a search reads
// whole leaves); ids are mapped back to the caller's order at the boundary.
struct KdTree::Impl {
  Matrix3Xf sorted;
  std::vector<int> original;  // slot -> caller's id
  std::vector<int> slot;      // caller's id -> slot
  CloudAdaptor adaptor;
  Tree tree;
  Impl(const Matrix3Xf& pts, int leaf)
      : sorted(pts), adaptor{sorted}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(leaf))) {
    tree.buildIndex();
    original.assign(tree.vAcc.begin(), tree.vAcc.end());
    slot.resize(original.size());
    for (size_t j = 0; j < original.size(); ++j) {
      slot[static_cast<size_t>(original[j])] = static_cast<int>(j);
      sorted.col(static_cast<Index>(j)) = pts.col(original[j]);
      tree.vAcc[j] = static_cast<int>(j);
    }
  }
};

KdTree::KdTree(Matrix3Xf points, int leaf_size) : points_(std::move(points)) {
  impl_ = std::make_unique<Impl>(points_, std::max(1, leaf_size));
}

KdTree::~KdTree() = default;

// Slots back to the caller's ids; empty slots get distance inf.
static int finish(int k, int* ids, float* d2, const std::vector<int>& original) {
  int found = 0;
  for (int j = 0; j < k; ++j) {
    if (ids[j] < 0) {
      d2[j] = std::numeric_limits<float>::infinity();
    } else {
      ids[j] = original[static_cast<size_t>(ids[j])];
      ++found;
    }
  }
  return found;
}

int KdTree::knn(const float* q, int k, int* ids, float* d2, float max_dist2) const {
  if (k <= 0) return 0;
  if (size() == 0) {
    std::fill_n(ids, k, -1);
    std::fill_n(d2, k, std::numeric_limits<float>::infinity());
    return 0;
  }
  BoundedKnn result(k, ids, d2, max_dist2);
  impl_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  return finish(k, ids, d2, impl_->original);
}

int KdTree::knn_seeded(const float* q, int k, const int* seeds, int n_seeds, int* ids, float* d2,
                       float max_dist2) const {
  if (k <= 0) return 0;
  if (size() == 0 || n_seeds < k) return knn(q, k, ids, d2, max_dist2);
  int slots[64];
  const int n = std::min(k, 64);
  for (int s = 0; s < n; ++s)
    slots[s] = seeds[s] >= 0 && seeds[s] < size() ? impl_->slot[static_cast<size_t>(seeds[s])] : -1;
  BoundedKnn result(k, ids, d2, candidate_bound(impl_->sorted, q, slots, n, max_dist2));
  impl_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  return finish(k, ids, d2, impl_->original);
}

void KdTree::knn_all(int k, int* ids, float* dists2, float max_dist2) const {
  if (k <= 0) return;
  const Impl& t = *impl_;
  std::vector<int> prev(static_cast<size_t>(k), -1);  // last query's answer, in slots
  for (Index s = 0; s < size(); ++s) {
    // Leaf order: consecutive queries are neighbours, so the last answer bounds this search from the start.
    const float* q = t.sorted.col(s).data();
    const Index at = static_cast<Index>(t.original[static_cast<size_t>(s)]) * k;
    BoundedKnn result(k, ids + at, dists2 + at, candidate_bound(t.sorted, q, prev.data(), k, max_dist2));
    t.tree.findNeighbors(result, q, nanoflann::SearchParams());
    std::copy(ids + at, ids + at + k, prev.begin());
    finish(k, ids + at, dists2 + at, t.original);
  }
}

}  // namespace robicp
