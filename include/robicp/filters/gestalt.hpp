#pragma once
// GestaltDataPointsFilter (Bosse & Zlot, ICRA 2013): keypoints, one random point per voxel kept with
// probability ratio, each described by the points within `radius` of it along every axis: normal and
// eigen-decomposition of their scatter, and the Gestalt descriptor, the mean and variance of their heights
// in 4 rings x 8 sectors around the keypoint, in a frame turned to the normal's horizontal direction.
// Keypoints with a planar (planarity > 0.9) or horizontal (normal within 10 deg of vertical) neighbourhood are
// dropped. Writes the normals, "means" (3), "eigValues" (3), "eigVectors" (9), "covariance" (9),
// "gestaltMeans" (32), "gestaltVariances" (32), "warpedXYZ" (3) and "gestaltShapes" (2), each optional.
#include <limits>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct GestaltOptions {
  double ratio = 0.1;                               // probability of keeping a voxel's keypoint
  float radius = 5;                                 // half side of the neighbourhood box (m), 4 rings of radius / 4
  int knn = 7;                                      // declared by libpointmatcher, unused by its Gestalt filter
  Eigen::Vector3f voxel = Eigen::Vector3f::Ones();  // voxel sides (m)
  float max_box_dim = std::numeric_limits<float>::infinity();        // declared, unused (as in libpointmatcher)
  double max_time_window = std::numeric_limits<double>::infinity();  // declared, unused (as in libpointmatcher)
  bool average_existing_descriptors = true;                          // declared, unused (as in libpointmatcher)
  bool keep_means = false, keep_normals = true, keep_eigen_values = false, keep_eigen_vectors = false;
  bool keep_covariances = false, keep_gestalt_features = true;
};

class GestaltFilter : public DataFilter {
 public:
  explicit GestaltFilter(GestaltOptions options = {}) : o_(options) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "GestaltDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override { return 64 * static_cast<std::uint64_t>(points); }

 private:
  GestaltOptions o_;
};

}  // namespace robicp
