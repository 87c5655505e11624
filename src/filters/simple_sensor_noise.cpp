#include "robicp/filters/simple_sensor_noise.hpp"

#include <algorithm>
#include <limits>
#include <memory>

namespace robicp {

namespace {
// A laser's noise model (Pomerleau et al., 2012, as libpointmatcher's SimpleSensorNoise): the larger of the depth
// noise and the beam's footprint (half-angle times range plus its size at the exit).
struct LaserModel {
  double min_radius, beam_angle, beam_const;  // m, rad, m
};
constexpr LaserModel kLasers[] = {
    {0.012, 0.0068, 0.0008},   // Sick LMS-1xx
    {0.028, 0.0013, 0.0001},   // Hokuyo URG-04LX
    {0.018, 0.0006, 0.0015},   // Hokuyo UTM-30LX
    {0, 0, 0},                 // Kinect / Xtion: quadratic in range, below
    {0.004, 0.0053, -0.0092},  // Sick TiM3xx
};
}  // namespace

SimpleSensorNoiseFilter::SimpleSensorNoiseFilter(NoiseSensor sensor, double gain) : sensor_(sensor), gain_(gain) {}

float SimpleSensorNoiseFilter::noise(double range) const {
  if (sensor_ == NoiseSensor::Kinect) return static_cast<float>(0.5 * 0.00285 * range * range);
  const LaserModel& m = kLasers[static_cast<int>(sensor_)];
  return static_cast<float>(std::max(m.min_radius, m.beam_angle * range + m.beam_const));
}

// gain is accepted and left unused, as libpointmatcher's code does (its documentation says it scales the noise).
void SimpleSensorNoiseFilter::apply(PointCloud& cloud, Rng&) const {
  Eigen::MatrixXf values(1, cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) values(0, i) = noise(cloud.points.col(i).cast<double>().norm());
  cloud.set_descriptor("simpleSensorNoise", std::move(values));
}

ModuleSpec SimpleSensorNoiseFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {
      "SimpleSensorNoiseDataPointsFilter",
      "Adds 'simpleSensorNoise': each point's noise radius (m) from its range, for a sensor model",
      {int_param("sensorType", 0,
                 "0: Sick LMS-1xx, 1: Hokuyo URG-04LX, 2: Hokuyo UTM-30LX, 3: Kinect / Xtion, 4: Sick TiM3xx", 0, 4),
       double_param("gain", 1, "uncertainty gain for an untrusted source (accepted; unused, as in libpointmatcher)", 1,
                    inf)}};
}

std::unique_ptr<DataFilter> SimpleSensorNoiseFilter::create(const Params& p) {
  return std::make_unique<SimpleSensorNoiseFilter>(static_cast<NoiseSensor>(p.get_int("sensorType")),
                                                   p.get_double("gain"));
}

}  // namespace robicp
