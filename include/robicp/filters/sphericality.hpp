#pragma once
// SphericalityDataPointsFilter: how much each point's neighbourhood looks like a uniform blob (+1) or a plane
// (-1), from its three "eigValues" (SurfaceNormalDataPointsFilter with keepEigenValues: 1). Writes
// "sphericality" = "unstructureness" - "structureness" (Kubelka et al., JFR 2020, eq. 1), each 1 x N.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

struct SphericalityValues {
  float sphericality, unstructureness, structureness;
};

class SphericalityFilter : public DataFilter {
 public:
  SphericalityFilter(bool keep_unstructureness, bool keep_structureness)
      : keep_unstructureness_(keep_unstructureness), keep_structureness_(keep_structureness) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "SphericalityDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  // The three values of one point's eigenvalues, in any order: NaN if the largest is zero or one is negative,
  // zeros if only the largest is non-zero.
  static SphericalityValues of(Eigen::Vector3f eigen_values);

 private:
  bool keep_unstructureness_, keep_structureness_;
};

}  // namespace robicp
