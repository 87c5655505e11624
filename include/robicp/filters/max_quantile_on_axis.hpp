#pragma once
// MaxQuantileOnAxisDataPointsFilter: removes the points at or beyond the `ratio` quantile of one coordinate
// (removeBeyond), or at or under it.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

class MaxQuantileOnAxisFilter : public DataFilter {
 public:
  MaxQuantileOnAxisFilter(int dim = 0, double ratio = 0.5, bool remove_beyond = true);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "MaxQuantileOnAxisDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override { return 12 * static_cast<std::uint64_t>(points); }

 private:
  int dim_;
  double ratio_;
  bool remove_beyond_;
};

}  // namespace robicp
