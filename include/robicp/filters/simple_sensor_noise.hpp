#pragma once
// SimpleSensorNoiseDataPointsFilter: descriptor "simpleSensorNoise" (1 x N), the noise radius (m) of each point
// for one of five sensor models, from its range (the sensor at the origin).
#include "robicp/filters/data_filter.hpp"

namespace robicp {

enum class NoiseSensor { SickLms1xx = 0, HokuyoUrg04lx = 1, HokuyoUtm30lx = 2, Kinect = 3, SickTim3xx = 4 };

class SimpleSensorNoiseFilter : public DataFilter {
 public:
  explicit SimpleSensorNoiseFilter(NoiseSensor sensor = NoiseSensor::SickLms1xx, double gain = 1);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "SimpleSensorNoiseDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  // The noise radius of a point at range r (m).
  float noise(double range) const;
  std::uint64_t working_bytes(Index points) const override { return 4 * static_cast<std::uint64_t>(points); }

 private:
  NoiseSensor sensor_;
  double gain_;
};

}  // namespace robicp
