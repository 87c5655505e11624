#include "robicp/filters/remove_sensor_bias.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include "util/descriptors.hpp"

namespace robicp {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPulseLength = 50e-9;       // s
constexpr double kPulseIntensity = 0.39;     // W m^-2
constexpr double kWavelength = 905e-9;       // m
constexpr double kLightSpeed = 299792458.0;  // m s^-1

// Beam aperture (rad) and the weights of the two bias terms, fitted per sensor (libpointmatcher's values).
struct Lidar {
  double aperture, k_shift, k_curvature;
};
Lidar lidar(LidarModel m) {
  return m == LidarModel::SickLms1xx ? Lidar{0.0075049, 6.08040951, 3.17921789e-03}
                                     : Lidar{0.0014835, 1.03211569e+01, 7.07893371e-03};
}

// The return pulse near its start, a1 t + a2 t^2 + a3 t^3 (+ a constant), for a target at `depth` (m) seen at
// incidence `theta` (rad): Laconte et al. 2019, as libpointmatcher's RemoveSensorBias.cpp evaluates it.
struct Pulse {
  double a1, a2, a3;
};
Pulse pulse(double depth, double theta, double aperture) {
  const double sigma = kPulseLength / std::sqrt(2 * kPi), sc = sigma * kLightSpeed;
  const double w0 = kWavelength / (kPi * aperture);
  const double cos = std::cos(theta), sin = std::sin(theta), tan = std::tan(theta), dt = depth * tan;
  const double A = 2 * dt * dt / (sc * sc) + 2 / (aperture * aperture);
  const double K1 = cos * cos * cos, K2 = 3 * cos * cos * sin;
  const double beam = kPulseIntensity * std::pow(w0 / (aperture * depth * cos), 2);
  const double L1 = beam * std::sqrt(kPi) * std::erf(aperture * std::sqrt(A)) / (2 * std::pow(A, 1.5));
  const double L2 = beam * K2 / (2 * A);
  Pulse p;
  p.a1 = -2 * dt * (L1 * K2 - 2 * L2 * aperture * std::exp(-A * aperture * aperture)) / (sigma * sigma * kLightSpeed);
  p.a2 = -L1 * 2 * A * K1 * (sc * cos * sc * cos * A + 2 * std::pow(cos * depth, 2) - 2 * depth * depth) /
         (2 * std::pow(kLightSpeed * cos, 2) * std::pow(sigma, 4) * A);
  p.a3 = L1 * K2 * dt * (sc * sc * A - 2 * dt * dt) / (std::pow(sigma, 6) * std::pow(kLightSpeed, 3) * A);
  return p;
}

// Range correction (m, along the observation direction): the shift of the pulse's peak (the root of its
// derivative) and the change of its curvature against normal incidence, weighted per sensor.
double range_correction(const Lidar& s, double depth, double theta) {
  const Pulse p = pulse(depth, theta, s.aperture), normal = pulse(depth, 0, s.aperture);
  const double peak = theta < 1e-5 ? 0 : (-2 * p.a2 - std::sqrt(4 * p.a2 * p.a2 - 12 * p.a1 * p.a3)) / (6 * p.a3);
  const double shift = peak * kLightSpeed / 2;
  const double curvature = 1 - 2 * normal.a2 / (2 * p.a2 + 6 * peak * p.a3);
  return s.k_shift * shift + s.k_curvature * curvature;
}

}  // namespace

void RemoveSensorBiasFilter::apply(PointCloud& cloud, Rng&) const {
  const Eigen::MatrixXf& angles = require_descriptor(cloud, "incidenceAngles", name(), 1);
  const Eigen::MatrixXf& dirs = require_descriptor(cloud, "observationDirections", name(), 3);
  const Lidar s = lidar(sensor_);
  const float limit = static_cast<float>(angle_threshold_deg_ / 180 * kPi);
  std::vector<Index> keep;
  keep.reserve(static_cast<size_t>(cloud.size()));
  for (Index i = 0; i < cloud.size(); ++i) {
    const float theta = angles(0, i);
    if (!(theta >= 0 && theta < limit)) continue;  // near 90 degrees the model's correction is unreliable
    const Eigen::Vector3f d = dirs.col(i);
    const double depth = d.cast<double>().norm();
    cloud.points.col(i) += static_cast<float>(range_correction(s, depth, theta)) * d.normalized();
    keep.push_back(i);
  }
  if (static_cast<Index>(keep.size()) != cloud.size()) cloud.select(keep);
}

ModuleSpec RemoveSensorBiasFilter::spec() {
  return {"RemoveSensorBiasDataPointsFilter",
          "Corrects the range bias due to the incidence angle and removes points beyond angleThreshold; needs "
          "incidenceAngles and observationDirections",
          {int_param("sensorType", 0, "lidar model: 0 SICK LMS-1xx, 1 Velodyne HDL-32E", 0, 1),
           double_param("angleThreshold", 88, "points at this incidence angle (degrees) or more are removed", 0, 90)}};
}

std::unique_ptr<DataFilter> RemoveSensorBiasFilter::create(const Params& p) {
  return std::make_unique<RemoveSensorBiasFilter>(static_cast<LidarModel>(p.get_int("sensorType")),
                                                  p.get_double("angleThreshold"));
}

}  // namespace robicp
