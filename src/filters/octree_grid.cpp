#include "robicp/filters/octree_grid.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "octree.hpp"

namespace robicp {

namespace {

// One column per leaf: the mean of the leaf's columns of `m` (summed in double).
template <class M>
M leaf_means(const M& m, const OctreeLeaves& leaves) {
  M out(m.rows(), leaves.count());
  Eigen::VectorXd sum(m.rows());
  for (Index l = 0; l < leaves.count(); ++l) {
    sum.setZero();
    for (size_t j = leaves.begin[l]; j < leaves.begin[l + 1]; ++j) sum += m.col(leaves.ids[j]).template cast<double>();
    out.col(l) = (sum / static_cast<double>(leaves.size(l))).template cast<typename M::Scalar>();
  }
  return out;
}

// The centroid sampling: every leaf becomes the mean of its points, normals and descriptors. Mean normals are
// re-normalised (as VoxelGrid's); libpointmatcher leaves them shorter than 1.
void replace_by_centroids(PointCloud& cloud, const OctreeLeaves& leaves) {
  cloud.points = leaf_means(cloud.points, leaves);
  if (cloud.normals.cols() > 0) {
    cloud.normals = leaf_means(cloud.normals, leaves);
    for (Index l = 0; l < leaves.count(); ++l) {
      const float len = cloud.normals.col(l).norm();
      if (leaves.size(l) > 1 && len > 0) cloud.normals.col(l) /= len;
    }
  }
  for (auto& [name, d] : cloud.descriptors) d = leaf_means(d, leaves);
}

// The leaf's point nearest the mean of its points (the first such, by index).
Index medoid(const Matrix3Xf& pts, const OctreeLeaves& leaves, Index l) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t j = leaves.begin[l]; j < leaves.begin[l + 1]; ++j) mean += pts.col(leaves.ids[j]).cast<double>();
  mean /= static_cast<double>(leaves.size(l));
  Index best = leaves.ids[leaves.begin[l]];
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t j = leaves.begin[l]; j < leaves.begin[l + 1]; ++j) {
    const double d2 = (pts.col(leaves.ids[j]).cast<double>() - mean).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best = leaves.ids[j];
  }
  return best;
}

}  // namespace

void OctreeGridFilter::apply(PointCloud& cloud, Rng& rng) const {
  if (cloud.empty()) return;
  const OctreeLeaves leaves = octree_leaves(cloud.points, o_.max_points, static_cast<float>(o_.max_size));
  if (o_.sampling == OctreeSampling::Centroid) {
    replace_by_centroids(cloud, leaves);
    return;
  }
  std::vector<Index> keep(static_cast<size_t>(leaves.count()));
  for (Index l = 0; l < leaves.count(); ++l) {
    const size_t b = leaves.begin[l], n = leaves.size(l);
    switch (o_.sampling) {
      // Uniform over the leaf: libpointmatcher's index (n - 1) rand() / RAND_MAX all but skips the last point.
      case OctreeSampling::Random:
        keep[l] = leaves.ids[b + std::min(n - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(n)))];
        break;
      case OctreeSampling::Medoid: keep[l] = medoid(cloud.points, leaves, l); break;
      default: keep[l] = leaves.ids[b];
    }
  }
  cloud.select(keep);
}

ModuleSpec OctreeGridFilter::spec() {
  return {"OctreeGridDataPointsFilter",
          "Subsampling: one point per leaf of an octree split down to maxPointByNode points or maxSizeByNode side",
          {bool_param("buildParallel", true, "accepted for libpointmatcher configs; the result does not depend on it"),
           int_param("maxPointByNode", 1, "a node with at most this many points is not split", 1, 4294967295.0),
           double_param("maxSizeByNode", 0, "a node whose side is at most this (m) is not split", 0),
           int_param("samplingMethod", 0,
                     "0 first point, 1 random point, 2 centroid, 3 medoid (point nearest the centroid)", 0, 3)}};
}

std::unique_ptr<DataFilter> OctreeGridFilter::create(const Params& p) {
  OctreeGridOptions o;
  o.build_parallel = p.get_bool("buildParallel");
  o.max_points = static_cast<size_t>(p.get_int("maxPointByNode"));
  o.max_size = p.get_double("maxSizeByNode");
  o.sampling = static_cast<OctreeSampling>(p.get_int("samplingMethod"));
  return std::make_unique<OctreeGridFilter>(o);
}

}  // namespace robicp
