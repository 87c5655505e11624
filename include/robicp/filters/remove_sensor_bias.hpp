#pragma once
// RemoveSensorBiasDataPointsFilter: moves each point along its observation direction by the range bias that
// the incidence angle causes (a model of the lidar's return pulse, Laconte et al., ICRA 2019; libpointmatcher's
// DataPointsFilters/RemoveSensorBias), and removes the points whose incidence angle is unknown (NaN), negative
// or at least angleThreshold. Needs incidenceAngles and observationDirections (the vector to the sensor).
#include "robicp/filters/data_filter.hpp"

namespace robicp {

enum class LidarModel { SickLms1xx = 0, VelodyneHdl32E = 1 };

class RemoveSensorBiasFilter : public DataFilter {
 public:
  explicit RemoveSensorBiasFilter(LidarModel sensor = LidarModel::SickLms1xx, double angle_threshold_deg = 88)
      : sensor_(sensor), angle_threshold_deg_(angle_threshold_deg) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "RemoveSensorBiasDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  LidarModel sensor_;
  double angle_threshold_deg_;
};

}  // namespace robicp
