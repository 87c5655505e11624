#pragma once
// ShadowDataPointsFilter: removes the points whose normal is nearly perpendicular to the line of sight (the
// sensor at the origin), the ghost points that a lidar leaves along depth edges. Needs normals.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

class ShadowFilter : public DataFilter {
 public:
  explicit ShadowFilter(double eps = 0.1);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "ShadowDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override { return 8 * static_cast<std::uint64_t>(points); }

 private:
  double sin_eps_;
};

}  // namespace robicp
