#include "robicp/datasets/sim/environments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robicp/error.hpp"

namespace robicp::study::sim {

World make_world(Environment environment, std::uint64_t seed, int scans) {
  if (scans < 1) throw Error("sim: a world needs at least one scan pose");
  switch (environment) {
    case Environment::Structured: return make_building(seed, scans);
    case Environment::SemiStructured: return make_park(seed, scans);
    case Environment::Unstructured: return make_forest(seed, scans);
    case Environment::Unknown: break;
  }
  throw Error("sim: no simulated environment for type 'unknown'");
}

namespace {

// The point at arc length s along the polyline, and the direction of travel there.
std::pair<Eigen::Vector2d, Eigen::Vector2d> point_at(const std::vector<Eigen::Vector2d>& w, double s) {
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const Eigen::Vector2d d = w[i + 1] - w[i];
    const double len = d.norm();
    if (s <= len || i + 2 == w.size()) return {w[i] + std::min(s, len) * d / len, d / len};
    s -= len;
  }
  return {w.front(), Eigen::Vector2d::UnitX()};
}

}  // namespace

std::vector<Eigen::Isometry3d> walk(const std::vector<Eigen::Vector2d>& waypoints, int n, double height,
                                    const std::function<double(double, double)>& ground, double yaw_jitter,
                                    double tilt, Rng& rng) {
  if (waypoints.size() < 2) throw Error("sim: a walk needs at least two waypoints");
  double length = 0;
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) length += (waypoints[i + 1] - waypoints[i]).norm();
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < n; ++k) {
    const auto [p, dir] = point_at(waypoints, n == 1 ? 0 : length * k / (n - 1));
    const double yaw = std::atan2(dir.y(), dir.x()) + rng.uniform(-yaw_jitter, yaw_jitter);
    const double tilt_axis = rng.uniform(0, 6.283185307179586), tilt_angle = rng.uniform(0, tilt);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(tilt_angle, Vec3(std::cos(tilt_axis), std::sin(tilt_axis), 0)) *
                  Eigen::AngleAxisd(yaw, Vec3::UnitZ()))
                     .toRotationMatrix();
    T.translation() = Vec3(p.x(), p.y(), ground(p.x(), p.y()) + height);
    poses.push_back(T);
  }
  return poses;
}

Eigen::Vector2d uniform_point(Rng& rng, double x0, double x1, double y0, double y1) {
  const double x = rng.uniform(x0, x1);
  const double y = rng.uniform(y0, y1);
  return {x, y};
}

double distance_to_path(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& w) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const Eigen::Vector2d ab = w[i + 1] - w[i];
    const double s = std::clamp((p - w[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (w[i] + s * ab - p).norm());
  }
  return best;
}

std::vector<HeightField::Wave> random_waves(Rng& rng, int n, double min_wavelength, double max_wavelength,
                                            double min_amplitude, double max_amplitude) {
  constexpr double kTwoPi = 6.283185307179586;
  std::vector<HeightField::Wave> waves;
  for (int i = 0; i < n; ++i) {
    const double k = kTwoPi / rng.uniform(min_wavelength, max_wavelength), dir = rng.uniform(0, kTwoPi);
    // Braced initialisation evaluates left to right: the draws keep their order (same scenes per seed).
    waves.push_back({rng.uniform(min_amplitude, max_amplitude), k * std::cos(dir), k * std::sin(dir), rng.uniform(0, kTwoPi)});
  }
  return waves;
}

}  // namespace robicp::study::sim
