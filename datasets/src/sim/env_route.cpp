// The indoor-outdoor route of the paper's mapping test (its Fig. 4): a long corridor of a building that
// opens onto a park, a loop through the park, and back along the corridor to the start.
#include <cmath>

#include "robicp/datasets/sim/environments.hpp"
#include "robicp/datasets/sim/shapes.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kCorridorEnd = 36;  // the corridor runs along x from 0 to here, y in [-1.6, 1.6]
constexpr double kHalfWidth = 1.6, kHeight = 3.2;

// The corridor: walls with recessed doors every 6-9 m, a few pillars and notice boards, a ceiling,
// its east end open onto the park through a wide doorway in the facade.
void add_corridor(Scene& s, Rng& rng) {
  for (double side : {-1.0, 1.0}) {
    std::vector<Opening> doors;
    for (double x = rng.uniform(3, 5); x < kCorridorEnd - 3; x += rng.uniform(6, 9)) doors.push_back({x, x + 1.0, 2.1});
    add_wall(s, {0, side * kHalfWidth}, {kCorridorEnd, side * kHalfWidth}, 0, kHeight, 0.2, doors);
    for (const Opening& d : doors)  // the door leaves, recessed 0.3 m behind the wall line
      add_block(s, Vec3(0.5 * (d.from + d.to), side * (kHalfWidth + 0.35), 0), Vec3(1.0, 0.05, 2.1));
    for (double x = rng.uniform(5, 8); x < kCorridorEnd - 4; x += rng.uniform(9, 13))
      add_block(s, Vec3(x, side * (kHalfWidth - 0.15), 0), Vec3(0.4, 0.3, kHeight));  // pilaster
    add_block(s, Vec3(rng.uniform(8, 28), side * (kHalfWidth - 0.05), 1.2), Vec3(1.2, 0.05, 0.8));  // board
  }
  add_wall(s, {0, -kHalfWidth}, {0, kHalfWidth}, 0, kHeight, 0.2);  // the closed west end
  s.emplace<Plane>(Vec3::UnitZ(), 0.0);                               // floor and, outside, the ground
  add_block(s, Vec3(0.5 * kCorridorEnd, 0, kHeight), Vec3(kCorridorEnd, 2 * kHalfWidth + 0.4, 0.2));  // ceiling
  // The facade towards the park, with the doorway (2.4 m wide) at the corridor's end.
  add_wall(s, {kCorridorEnd, -20}, {kCorridorEnd, 20}, 0, 9, 0.3, {{18.8, 21.2, 2.6}});
}

void add_tree(Scene& s, const Vec3& foot, Rng& rng) {
  const double r = rng.uniform(0.15, 0.3), h = rng.uniform(2.2, 3.2);
  s.add(std::make_unique<Frustum>(foot, Vec3::UnitZ(), h, r, 0.8 * r));
  const double size = rng.uniform(1.8, 3.0);
  s.emplace<Sphere>(foot + Vec3(0, 0, h + 0.7 * size), size);
}

// The park east of the facade: trees, shrubs, benches and lamp posts along the loop (its straight legs),
// everything clear of the path actually walked.
void add_park(Scene& s, const std::vector<Eigen::Vector2d>& loop, const std::vector<Eigen::Vector2d>& walked, Rng& rng) {
  for (int placed = 0, tries = 0; placed < 70 && tries < 6000; ++tries) {
    const Eigen::Vector2d p = uniform_point(rng, kCorridorEnd + 3, 95, -30, 30);
    if (distance_to_path(p, walked) < 3.5) continue;
    add_tree(s, Vec3(p.x(), p.y(), 0), rng);
    ++placed;
  }
  for (int placed = 0, tries = 0; placed < 40 && tries < 4000; ++tries) {
    const Eigen::Vector2d p = uniform_point(rng, kCorridorEnd + 2, 90, -28, 28);
    if (distance_to_path(p, walked) < 2.0) continue;
    s.emplace<Sphere>(Vec3(p.x(), p.y(), -0.2), rng.uniform(0.5, 1.1));
    ++placed;
  }
  // Lamp posts every 7 m along both sides of the path (campus paths are lit), bollards at the door.
  for (size_t i = 0; i + 1 < loop.size(); ++i) {
    const Eigen::Vector2d a = loop[i], u = (loop[i + 1] - a).normalized(), side(-u.y(), u.x());
    for (double t = 3; t < (loop[i + 1] - a).norm() - 2; t += 7)
      for (double sgn : {-1.0, 1.0}) {
        const Eigen::Vector2d q = a + t * u + sgn * rng.uniform(2.2, 3.0) * side;
        if (distance_to_path(q, walked) < 1.5) continue;
        s.add(std::make_unique<Frustum>(Frustum::cylinder(Vec3(q.x(), q.y(), 0), Vec3(q.x(), q.y(), 3.5), 0.08)));
      }
  }
  for (double y : {-2.5, -1.8, 1.8, 2.5}) s.add(std::make_unique<Frustum>(Frustum::cylinder(Vec3(kCorridorEnd + 1.5, y, 0), Vec3(kCorridorEnd + 1.5, y, 0.9), 0.1)));
  for (size_t i = 1; i + 1 < loop.size(); ++i) {  // a bench and a lamp post beside each leg of the loop
    const Eigen::Vector2d u = (loop[i + 1] - loop[i]).normalized(), right(u.y(), -u.x());
    const Eigen::Vector2d bench = 0.5 * (loop[i] + loop[i + 1]) + 2.0 * right, lamp = loop[i] - 1.6 * right;
    if (distance_to_path(bench, walked) > 1.5) add_bench(s, Vec3(bench.x(), bench.y(), 0), std::atan2(u.y(), u.x()));
    if (distance_to_path(lamp, walked) > 1.2) {
      s.add(std::make_unique<Frustum>(Frustum::cylinder(Vec3(lamp.x(), lamp.y(), 0), Vec3(lamp.x(), lamp.y(), 4), 0.06)));
      s.emplace<Sphere>(Vec3(lamp.x(), lamp.y(), 4.15), 0.2);
    }
  }
}

// Chaikin corner cutting: the polyline with its corners rounded (a robot turns gradually, and its yaw
// follows the direction of travel).
std::vector<Eigen::Vector2d> rounded(std::vector<Eigen::Vector2d> w, int passes) {
  for (int k = 0; k < passes; ++k) {
    std::vector<Eigen::Vector2d> out = {w.front()};
    for (size_t i = 0; i + 1 < w.size(); ++i) {
      out.push_back(0.75 * w[i] + 0.25 * w[i + 1]);
      out.push_back(0.25 * w[i] + 0.75 * w[i + 1]);
    }
    out.push_back(w.back());
    w = out;
  }
  return w;
}

}  // namespace

World make_route(std::uint64_t seed, int scans) {
  Rng rng(derive_seed(seed, 0x7047E));
  World world;
  // Out along the corridor, a loop through the park, and back in: start and end at the same place.
  const std::vector<Eigen::Vector2d> out = {{2, 0}, {kCorridorEnd, 0}, {kCorridorEnd + 8, 0}};
  const std::vector<Eigen::Vector2d> loop = {{kCorridorEnd + 8, 0}, {60, -14}, {78, -4}, {74, 14}, {56, 12}, {kCorridorEnd + 8, 0}};
  std::vector<Eigen::Vector2d> route = out;
  route.insert(route.end(), loop.begin() + 1, loop.end());
  route.push_back({kCorridorEnd, 0});
  route.push_back({2, 0.001});  // back to the start (off by a hair: the walk needs a direction there)
  route = rounded(route, 4);    // the path walked: trees and shrubs keep clear of it, not of the corners
  add_corridor(world.scene, rng);
  add_park(world.scene, loop, route, rng);
  world.scene.build();
  world.path = walk(route, scans, 0.6, [](double, double) { return 0.0; }, 0.02, 0.01, rng);
  return world;
}

}  // namespace robicp::study::sim
