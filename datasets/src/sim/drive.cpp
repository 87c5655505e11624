// Driven sequences' paths: smooth closed courses a robot drives, and the poses it scans from along them.
#include <algorithm>
#include <cmath>

#include "robicp/datasets/sim/environments.hpp"
#include "robicp/error.hpp"

namespace robicp::study::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector2d left_of(const Eigen::Vector2d& u) { return {-u.y(), u.x()}; }

// The arc of `radius` about `centre` from angle a0 to a1 (rad, either way), sampled about every `step` m.
void append_arc(std::vector<Eigen::Vector2d>& out, const Eigen::Vector2d& centre, double radius, double a0, double a1,
                double step) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) * radius / step)));
  for (int k = 1; k <= n; ++k) {
    const double a = a0 + (a1 - a0) * k / n;
    out.push_back(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
}
}  // namespace

std::vector<Eigen::Vector2d> round_corners(const std::vector<Eigen::Vector2d>& w, double radius, double step) {
  if (w.size() < 2) throw Error("sim: a drive needs at least two waypoints");
  std::vector<Eigen::Vector2d> out = {w.front()};
  for (size_t k = 1; k + 1 < w.size(); ++k) {
    const Eigen::Vector2d u = (w[k] - w[k - 1]).normalized(), v = (w[k + 1] - w[k]).normalized();
    const double turn = std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));  // signed, left positive
    if (std::abs(turn) < 1e-9) continue;
    // Tangent arc: its ends r tan(turn / 2) before and after the corner, its centre r to the inside.
    const double d = radius * std::tan(std::abs(turn) / 2), side = turn > 0 ? 1 : -1;
    const Eigen::Vector2d a = w[k] - d * u, centre = a + side * radius * left_of(u);
    out.push_back(a);
    const double a0 = std::atan2(a.y() - centre.y(), a.x() - centre.x());
    append_arc(out, centre, radius, a0, a0 + turn, step);
  }
  out.push_back(w.back());
  return out;
}

std::vector<Eigen::Vector2d> figure_eight(const Eigen::Vector2d& centre, double radius, int circles, double step) {
  std::vector<Eigen::Vector2d> out = {centre};
  for (int c = 0; c < circles; ++c) {
    // Even circles north of the centre counter-clockwise, odd ones south clockwise: both leave it heading +x.
    const double side = c % 2 == 0 ? 1 : -1;
    append_arc(out, centre + Eigen::Vector2d(0, side * radius), radius, -side * kPi / 2, -side * kPi / 2 + side * 2 * kPi, step);
  }
  return out;
}

std::vector<Eigen::Isometry3d> drive_poses(const std::vector<Eigen::Vector2d>& drive, double spacing, double height,
                                           const std::function<double(double, double)>& ground, Rng& rng) {
  if (!(spacing > 0)) throw Error("sim: a drive's scan spacing must be positive");
  double length = 0;
  for (size_t i = 0; i + 1 < drive.size(); ++i) length += (drive[i + 1] - drive[i]).norm();
  const int n = std::max(2, static_cast<int>(std::lround(length / spacing)) + 1);
  return walk(drive, n, height, ground, 0.02, 0.01, rng);  // a robot faces where it drives: little jitter
}

double clearance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& walk_path,
                 const std::vector<Eigen::Vector2d>& drive) {
  return std::min(distance_to_path(p, walk_path), distance_to_path(p, drive));
}

World make_drive(Environment environment, std::uint64_t seed, double spacing) {
  switch (environment) {
    case Environment::Structured: return drive_building(seed, spacing);
    case Environment::SemiStructured: return drive_park(seed, spacing);
    case Environment::Unstructured: return drive_forest(seed, spacing);
    case Environment::Unknown: break;
  }
  throw Error("sim: no simulated drive for type 'unknown'");
}

}  // namespace robicp::study::sim
