#pragma once
// ElipsoidsDataPointsFilter (surfels): splits the cloud into boxes of at most knn points (median cuts across
// the longest side) and describes each box by its mean, scatter and eigen-decomposition. samplingMethod 0 keeps
// each point of a box with probability ratio, carrying the box's descriptors; 1 replaces the box by one point
// at its mean. Boxes wider than maxBoxDim, or flatter than minPlanarity demands, or of rank < 2 are dropped.
#include <limits>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct ElipsoidsOptions {
  double ratio = 0.5;  // samplingMethod 0: probability of keeping a point
  int knn = 7;         // most points in a box
  int sampling_method = 0;
  float max_box_dim = std::numeric_limits<float>::infinity();
  double max_time_window = std::numeric_limits<double>::infinity();  // clouds carry no times: spread is 0
  float min_planarity = 0;
  bool average_existing_descriptors = true;  // samplingMethod 1: the box's point gets its points' mean descriptors
  bool keep_normals = true;                  // -> normals
  bool keep_densities = false;               // -> "densities" (1)
  bool keep_eigen_values = false;            // -> "eigValues" (3, ascending)
  bool keep_eigen_vectors = false;           // -> "eigVectors" (9)
  bool keep_covariances = false;             // -> "covariance" (9, the unnormalised scatter)
  bool keep_weights = false;                 // -> "weights" (1): points in the box
  bool keep_means = false;                   // -> "means" (3)
  bool keep_shapes = false;                  // -> "shapes" (3): planarity, cylindricality, sphericality
  bool keep_indices = false;                 // -> "pointIds", "pointX", "pointY", "pointZ" (knn each), "numOfNN" (1)
};

class ElipsoidsFilter : public DataFilter {
 public:
  explicit ElipsoidsFilter(ElipsoidsOptions options = {}) : o_(options) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "ElipsoidsDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override {
    return (32 + 4 * static_cast<std::uint64_t>(o_.keep_indices ? o_.knn : 0) * 4 + 128) *
           static_cast<std::uint64_t>(points);
  }

 private:
  bool needs_eigen() const;
  ElipsoidsOptions o_;
};

}  // namespace robicp
