#pragma once
// IncidenceAngleDataPointsFilter: descriptor "incidenceAngles" (1 x N), the angle (rad) between each point's
// normal and its observation direction, acos(n . d / |d|). Needs normals and observationDirections.
#include "robicp/filters/data_filter.hpp"

namespace robicp {

class IncidenceAngleFilter : public DataFilter {
 public:
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "IncidenceAngleDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
};

}  // namespace robicp
