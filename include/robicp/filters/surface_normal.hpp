#pragma once
// SurfaceNormalDataPointsFilter: PCA of each point's k nearest neighbours (the point included). The normal is
// the eigenvector of the smallest covariance eigenvalue; density, eigenvalues and -vectors, neighbour ids and
// the distance to the neighbours' mean are optional descriptors, named as in libpointmatcher.
#include <limits>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct SurfaceNormalOptions {
  int knn = 5;                                          // neighbours, the point itself included (>= 3)
  float max_dist = std::numeric_limits<float>::infinity();  // farther neighbours are ignored
  float epsilon = 0;  // libpointmatcher's approximate search; the search here is exact, which satisfies any epsilon
  bool keep_normals = true;        // -> PointCloud::normals
  bool keep_densities = false;     // -> "densities" (1 x N)
  bool keep_eigen_values = false;  // -> "eigValues" (3 x N, ascending)
  bool keep_eigen_vectors = false; // -> "eigVectors" (9 x N, eigenvectors column after column)
  bool keep_matched_ids = false;   // -> "matchedIds" (knn x N, -1 where fewer neighbours were found)
  bool keep_mean_dist = false;     // -> "meanDists" (1 x N)
  bool sort_eigen = false;         // accepted; the eigen solver always returns ascending eigenvalues
  bool smooth_normals = false;     // average each normal with its neighbours' (sign-aligned)
};

class MaxDensityFilter;

class SurfaceNormalFilter : public DataFilter {
 public:
  explicit SurfaceNormalFilter(SurfaceNormalOptions options = {});
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "SurfaceNormalDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  // Followed by MaxDensity: normals (eigen-decompositions) only for the points it keeps.
  bool apply_fused(const DataFilter& next, PointCloud& cloud, Rng& rng) const override;
  // k neighbour ids and distances per point, the kd-tree, the PCA outputs, the covariances kept when fused.
  std::uint64_t working_bytes(Index points) const override {
    return (8 * static_cast<std::uint64_t>(o_.knn) + 196) * static_cast<std::uint64_t>(points);
  }
  const SurfaceNormalOptions& options() const { return o_; }
  // Leaf size of the neighbourhood tree: k = 20 searches scan several leaves; 32 and 64 beat 16 by 5-8 % and 8 or
  // 128 lose (BM_Filter*); 64 searches as fast as 32 and its build (nanoflann) is 1 ms shorter at 37 k points.
  static constexpr int kTreeLeaf = 64;

 private:
  void run(PointCloud& cloud, const MaxDensityFilter* thin, Rng& rng) const;
  SurfaceNormalOptions o_;
};

}  // namespace robicp
