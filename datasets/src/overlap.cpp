#include "robicp/datasets/overlap.hpp"

#include <algorithm>
#include <cmath>

#include "robicp/matching/kdtree.hpp"

namespace robicp::study {

namespace {
Matrix3Xf finite_columns(const Matrix3Xf& points) {
  Index n = 0;
  Matrix3Xf out(3, points.cols());
  for (Index i = 0; i < points.cols(); ++i)
    if (points.col(i).allFinite()) out.col(n++) = points.col(i);
  out.conservativeResize(3, n);
  return out;
}

// Squared distance from each point to its k-th nearest other point (inf when the cloud is smaller).
std::vector<float> spacing2(const KdTree& tree, int k) {
  std::vector<int> ids(static_cast<std::size_t>(k) + 1);
  std::vector<float> d2(ids.size());
  std::vector<float> out(static_cast<std::size_t>(tree.size()));
  for (Index i = 0; i < tree.size(); ++i) {
    tree.knn(tree.points().col(i).data(), k + 1, ids.data(), d2.data());  // the first is the point itself
    out[static_cast<std::size_t>(i)] = d2[static_cast<std::size_t>(k)];
  }
  return out;
}
}  // namespace

OverlapReference::OverlapReference(const Matrix3Xf& reference_world, const OverlapOptions& options)
    : tree_(std::make_unique<KdTree>(finite_columns(reference_world))) {
  const float fixed2 = static_cast<float>(options.max_distance * options.max_distance);
  radius2_.assign(static_cast<std::size_t>(tree_->size()), fixed2);
  if (options.spacing_factor > 0 && options.spacing_k > 0 && tree_->size() > options.spacing_k) {
    const float f2 = static_cast<float>(options.spacing_factor * options.spacing_factor);
    const std::vector<float> s2 = spacing2(*tree_, options.spacing_k);
    for (std::size_t i = 0; i < radius2_.size(); ++i) radius2_[i] = std::max(fixed2, f2 * s2[i]);
  }
  for (float r2 : radius2_) max_radius2_ = std::max(max_radius2_, r2);
}

OverlapReference::~OverlapReference() = default;
OverlapReference::OverlapReference(OverlapReference&&) noexcept = default;
OverlapReference& OverlapReference::operator=(OverlapReference&&) noexcept = default;

double OverlapReference::overlap(const Matrix3Xf& reading_world) const {
  Index finite = 0, inside = 0;
  for (Index i = 0; i < reading_world.cols(); ++i) {
    if (!reading_world.col(i).allFinite()) continue;
    ++finite;
    int id = -1;
    float d2 = 0;
    // Bounded by the widest threshold; the nearest point's own threshold then decides.
    if (tree_->size() && tree_->knn(reading_world.col(i).data(), 1, &id, &d2, max_radius2_) > 0 &&
        d2 <= radius2_[static_cast<std::size_t>(id)])
      ++inside;
  }
  return finite ? static_cast<double>(inside) / static_cast<double>(finite) : 0.0;
}

double overlap(const PointCloud& reading_world, const PointCloud& reference_world, const OverlapOptions& options) {
  return OverlapReference(reference_world.points, options).overlap(reading_world.points);
}

Eigen::MatrixXd compute_overlap_matrix(const Dataset& dataset, const OverlapOptions& options) {
  const int n = dataset.size();
  std::vector<Matrix3Xf> world(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    PointCloud c = dataset.scan(i);
    c.descriptors.clear();  // only positions are needed; keeps N scans in memory cheaply
    c.normals.resize(3, 0);
    c.transform(dataset.pose(i));
    world[static_cast<std::size_t>(i)] = std::move(c.points);
  }
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  for (int r = 0; r < n; ++r) {
    const OverlapReference ref(world[static_cast<std::size_t>(r)], options);
    for (int c = 0; c < n; ++c)
      if (c != r) m(r, c) = ref.overlap(world[static_cast<std::size_t>(c)]);
  }
  return m;
}

}  // namespace robicp::study
