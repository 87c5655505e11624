#pragma once
// Sensor-relative orientation: observation directions, and normals flipped to face the sensor.
#include <Eigen/Core>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

// ObservationDirectionDataPointsFilter: descriptor "observationDirections" (3 x N) = sensor - point.
class ObservationDirectionFilter : public DataFilter {
 public:
  explicit ObservationDirectionFilter(Eigen::Vector3f sensor = Eigen::Vector3f::Zero()) : sensor_(sensor) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "ObservationDirectionDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  Eigen::Vector3f sensor_;
};

// OrientNormalsDataPointsFilter: flips normals so n . observationDirection >= 0 (towardCenter) or <= 0.
class OrientNormalsFilter : public DataFilter {
 public:
  explicit OrientNormalsFilter(bool toward_center = true) : toward_center_(toward_center) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "OrientNormalsDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  bool toward_center_;
};

}  // namespace robicp
