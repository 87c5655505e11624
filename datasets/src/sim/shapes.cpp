#include "robicp/datasets/sim/shapes.hpp"

#include <algorithm>
#include <cmath>

namespace robicp::study::sim {

Eigen::Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

void add_block(Scene& scene, const Vec3& foot, const Vec3& size, double yaw) {
  scene.emplace<Box>(foot + Vec3(0, 0, 0.5 * size.z()), 0.5 * size, yaw_rotation(yaw));
}

void add_wall(Scene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z0, double z1,
              double thickness, std::vector<Opening> openings) {
  const Eigen::Vector2d along = b - a;
  const double length = along.norm(), yaw = std::atan2(along.y(), along.x());
  auto segment = [&](double from, double to, double lo, double hi) {
    if (to - from < 1e-6 || hi - lo < 1e-6) return;
    const Eigen::Vector2d mid = a + (0.5 * (from + to) / length) * along;
    add_block(scene, Vec3(mid.x(), mid.y(), lo), Vec3(to - from, thickness, hi - lo), yaw);
  };
  std::sort(openings.begin(), openings.end(), [](const Opening& l, const Opening& r) { return l.from < r.from; });
  double s = 0;
  for (const Opening& o : openings) {
    segment(s, o.from, z0, z1);     // solid up to the gap
    segment(o.from, o.to, o.top, z1);  // lintel over it
    s = o.to;
  }
  segment(s, length, z0, z1);
}

void add_bench(Scene& scene, const Vec3& foot, double yaw) {
  const Eigen::Matrix3d R = yaw_rotation(yaw);
  auto local = [&](double x, double y, double z) { return Vec3(foot + R * Vec3(x, y, z)); };
  // Seat boards, then a backrest leaning back by 15 degrees.
  scene.emplace<Box>(local(0, 0, 0.45), Vec3(0.9, 0.22, 0.025), R);
  const Eigen::Matrix3d lean = R * Eigen::AngleAxisd(0.26, Vec3::UnitX()).toRotationMatrix();
  scene.emplace<Box>(local(0, -0.25, 0.72), Vec3(0.9, 0.02, 0.18), lean);
  for (double x : {-0.75, 0.75}) {
    scene.emplace<Box>(local(x, 0, 0.215), Vec3(0.03, 0.2, 0.215), R);   // leg frame
    scene.emplace<Box>(local(x, -0.24, 0.55), Vec3(0.03, 0.02, 0.3), R);  // back support
  }
}

}  // namespace robicp::study::sim
