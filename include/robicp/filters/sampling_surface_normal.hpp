#pragma once
// SamplingSurfaceNormalDataPointsFilter: splits space into boxes (each cut at the median of the box's widest side)
// until a box holds at most knn points; the PCA of each box gives its points' normal, density and eigen
// descriptors. Then either keeps each point with probability `ratio` (samplingMethod 0) or replaces each box by
// its mean (samplingMethod 1). Boxes wider than maxBoxDim, and boxes without a surface (covariance rank < 2)
// when an eigen descriptor is asked for, are dropped.
#include <limits>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct SamplingSurfaceNormalOptions {
  double ratio = 0.5;       // samplingMethod 0: probability of keeping a point
  int knn = 7;              // most points in a box (>= 3)
  int sampling_method = 0;  // 0: random, each point with probability ratio; 1: one point (the mean) per box
  float max_box_dim = std::numeric_limits<float>::infinity();  // wider boxes are dropped (m)
  bool average_existing_descriptors = true;  // samplingMethod 1: the box's mean of each descriptor, else one point's
  bool keep_normals = true;                  // -> PointCloud::normals
  bool keep_densities = false;               // -> "densities" (1 x N)
  bool keep_eigen_values = false;            // -> "eigValues" (3 x N, ascending)
  bool keep_eigen_vectors = false;           // -> "eigVectors" (9 x N, eigenvectors column after column)
};

class SamplingSurfaceNormalFilter : public DataFilter {
 public:
  explicit SamplingSurfaceNormalFilter(SamplingSurfaceNormalOptions options = {});
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "SamplingSurfaceNormalDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  // The points with their ids (16 bytes), each point's box, the kept ids, the new descriptors (64 bytes), and the
  // boxes (about 140 bytes, one per knn / 2 points at least).
  std::uint64_t working_bytes(Index points) const override {
    return (96 + 320 / static_cast<std::uint64_t>(o_.knn)) * static_cast<std::uint64_t>(points);
  }
  const SamplingSurfaceNormalOptions& options() const { return o_; }

 private:
  SamplingSurfaceNormalOptions o_;
};

}  // namespace robicp
