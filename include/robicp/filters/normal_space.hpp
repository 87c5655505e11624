#pragma once
// NormalSpaceDataPointsFilter: normal-space sampling (Rusinkiewicz and Levoy 2001, after libpointmatcher's
// DataPointsFilters/NormalSpace): points are bucketed by the direction of their normal (polar and azimuthal
// angle, steps of epsilon), then nbSample points are drawn, each from a bucket chosen uniformly among the
// non-empty ones and uniformly within it. Needs normals.
#include <cstdint>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

class NormalSpaceFilter : public DataFilter {
 public:
  explicit NormalSpaceFilter(Index nb_sample = 5000, std::uint64_t seed = 1, double epsilon = 0.09817477042);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "NormalSpaceDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  Index nb_sample_;
  std::uint64_t seed_;
  double epsilon_;
};

}  // namespace robicp
