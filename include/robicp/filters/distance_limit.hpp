#pragma once
// DistanceLimitDataPointsFilter: removes the points nearer than dist to the origin (dim -1) or below dist on
// axis dim (removeInside), or those beyond it: MinDist or MaxDist under one name, with strict bounds.
#include <memory>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

class DistanceLimitFilter : public DataFilter {
 public:
  DistanceLimitFilter(int dim = -1, double dist = 1, bool remove_inside = true);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "DistanceLimitDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override { crop_->apply(cloud, rng); }
  std::uint64_t working_bytes(Index points) const override { return crop_->working_bytes(points); }

 private:
  std::unique_ptr<const DataFilter> crop_;  // MinDistFilter (removeInside) or MaxDistFilter
};

}  // namespace robicp
