#include "robicp/datasets/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "robicp/error.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNoiseClip = 4;  // sigmas: keeps every return within a known band of its surface

double truncated_normal(Rng& rng) {
  for (;;) {
    const double n = rng.normal();
    if (std::abs(n) <= kNoiseClip) return n;
  }
}

}  // namespace

void validate(const LidarOptions& o) {
  if (o.beams < 1 || o.azimuth_steps < 1) throw Error("sim lidar: beams and azimuth_steps must be >= 1");
  if (!(o.elevation_min_deg <= o.elevation_max_deg) || o.elevation_min_deg < -90 || o.elevation_max_deg > 90)
    throw Error("sim lidar: elevations must satisfy -90 <= min <= max <= 90 degrees");
  if (!(o.min_range >= 0 && o.min_range < o.max_range)) throw Error("sim lidar: need 0 <= min_range < max_range");
  if (!(o.range_noise >= 0) || !(o.dropout >= 0 && o.dropout < 1))
    throw Error("sim lidar: need range_noise >= 0 and 0 <= dropout < 1");
}

Matrix3Xf ray_directions(const LidarOptions& o, double azimuth_offset) {
  Matrix3Xf dirs(3, static_cast<Index>(o.beams) * o.azimuth_steps);
  Index k = 0;
  for (int b = 0; b < o.beams; ++b) {
    const double s = o.beams == 1 ? 0.5 : static_cast<double>(b) / (o.beams - 1);
    const double el = (o.elevation_min_deg + s * (o.elevation_max_deg - o.elevation_min_deg)) * kPi / 180;
    for (int a = 0; a < o.azimuth_steps; ++a, ++k) {
      const double az = azimuth_offset + 2 * kPi * a / o.azimuth_steps;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      dirs.col(k) = d.cast<float>();
    }
  }
  return dirs;
}

PointCloud scan(const Scene& scene, const Eigen::Isometry3d& pose, const LidarOptions& o, std::uint64_t seed) {
  validate(o);
  Rng rng(seed);
  // A real scanner starts its turn anywhere: scans from the same pose do not sample the same points.
  const Matrix3Xf dirs = ray_directions(o, rng.uniform(0, 2 * kPi / o.azimuth_steps));
  std::vector<Eigen::Vector3f> points, normals;
  points.reserve(static_cast<size_t>(dirs.cols()));
  const Eigen::Matrix3d R = pose.linear();
  for (Index k = 0; k < dirs.cols(); ++k) {
    const Eigen::Vector3d d = dirs.col(k).cast<double>().normalized();
    // Draw for every ray, hit or not, so one ray's outcome does not shift the others' noise.
    const double noise = o.range_noise * truncated_normal(rng);
    const bool lost = rng.uniform() < o.dropout;
    const auto hit = scene.cast(Ray{pose.translation(), R * d}, o.max_range);
    if (!hit || lost) continue;
    const double range = hit->t + noise;
    if (range < o.min_range || range > o.max_range) continue;
    points.push_back((range * d).cast<float>());
    if (o.normals) {
      const Vec3 world = pose.translation() + hit->t * (R * d);
      Eigen::Vector3d n = R.transpose() * scene.primitive(hit->primitive).normal(world);
      if (n.dot(d) > 0) n = -n;  // face the scanner, as estimated normals would
      normals.push_back(n.cast<float>());
    }
  }
  PointCloud cloud;
  cloud.points.resize(3, static_cast<Index>(points.size()));
  for (size_t i = 0; i < points.size(); ++i) cloud.points.col(static_cast<Index>(i)) = points[i];
  if (o.normals) {
    cloud.normals.resize(3, static_cast<Index>(normals.size()));
    for (size_t i = 0; i < normals.size(); ++i) cloud.normals.col(static_cast<Index>(i)) = normals[i];
  }
  return cloud;
}

double visible_fraction(const Scene& scene, const Eigen::Isometry3d& pose, const LidarOptions& o,
                        const Matrix3Xf& points_world, int stride, double tolerance) {
  const Eigen::Isometry3d to_sensor = pose.inverse();
  const double el_min = o.elevation_min_deg * kPi / 180, el_max = o.elevation_max_deg * kPi / 180;
  Index seen = 0, tested = 0;
  for (Index k = 0; k < points_world.cols(); k += std::max(1, stride)) {
    const Eigen::Vector3d p = points_world.col(k).cast<double>();
    if (!p.allFinite()) continue;
    ++tested;
    const Eigen::Vector3d local = to_sensor * p;
    const double range = local.norm();
    if (range < o.min_range || range > o.max_range) continue;
    const double el = std::asin(std::clamp(local.z() / range, -1.0, 1.0));
    if (el < el_min || el > el_max) continue;
    const auto hit = scene.cast(Ray{pose.translation(), (p - pose.translation()) / range}, range + tolerance);
    if (!hit || hit->t >= range - tolerance) ++seen;
  }
  return tested > 0 ? static_cast<double>(seen) / static_cast<double>(tested) : 0.0;
}

}  // namespace robicp::study::sim
