#pragma once
// MaxDensityDataPointsFilter: thins dense regions. A point of density d > maxDensity survives with probability
// maxDensity / d (libpointmatcher), so the expected density left is the cap; sparser points are all kept.
// Needs the "densities" descriptor (SurfaceNormalDataPointsFilter with keepDensities: 1); it is not rewritten.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

class MaxDensityFilter : public DataFilter {
 public:
  explicit MaxDensityFilter(double max_density = 10);  // points per m^3
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "MaxDensityDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  // The decision for one point of this density (as the float descriptor holds it), drawing from rng only when
  // it is above the cap: apply makes it for every point, in order.
  bool keeps(float density, Rng& rng) const;

 private:
  double max_density_;
};

}  // namespace robicp
