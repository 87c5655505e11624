// Semi-structured environment: a park like ETH's Gazebo Summer. Gently rolling grass, a gazebo
// (platform, pillars, railings, conical roof), benches, lamp posts, sparse trees, hedges and the
// corner of a building.
#include <cmath>
#include <optional>

#include "robicp/datasets/sim/environments.hpp"
#include "robicp/datasets/sim/shapes.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalf = 50;  // the park spans [-kHalf, kHalf]^2: the walk plus the range around it

std::unique_ptr<HeightField> lawn(Rng& rng) {
  std::vector<HeightField::Wave> waves = random_waves(rng, 3, 15, 40, 0.05, 0.15);
  std::vector<HeightField::Bump> bumps;
  while (bumps.size() < 3) {  // mounds, away from the gazebo
    const Eigen::Vector2d c = uniform_point(rng, -30, 30, -30, 30);
    if (c.norm() > 12) bumps.push_back({c.x(), c.y(), rng.uniform(0.3, 0.8), rng.uniform(3, 6)});
  }
  const Eigen::AlignedBox2d region(Eigen::Vector2d(-kHalf, -kHalf), Eigen::Vector2d(kHalf, kHalf));
  return std::make_unique<HeightField>(region, 0.0, waves, bumps);
}

// An octagonal gazebo at the origin standing on the ground at height z0: entrances at +-x.
// Returns the radius of its platform (0.3 m above z0).
double add_gazebo(Scene& s, double z0, Rng& rng) {
  const double radius = rng.uniform(2.8, 3.5), top = z0 + 0.3 + rng.uniform(2.4, 2.8);
  s.add(std::make_unique<Frustum>(Vec3(0, 0, z0 - 0.3), Vec3::UnitZ(), 0.6, radius + 0.4, radius + 0.4));  // platform
  for (int k = 0; k < 8; ++k) {
    const double a0 = (k + 0.5) * kPi / 4, a1 = (k + 1.5) * kPi / 4;
    const Vec3 p0(radius * std::cos(a0), radius * std::sin(a0), z0 + 0.3);
    const Vec3 p1(radius * std::cos(a1), radius * std::sin(a1), z0 + 0.3);
    s.add(std::make_unique<Frustum>(Frustum::cylinder(p0, Vec3(p0.x(), p0.y(), top), 0.12)));
    const Vec3 mid = 0.5 * (p0 + p1);
    const double yaw = std::atan2(p1.y() - p0.y(), p1.x() - p0.x()), side = (p1 - p0).norm();
    add_block(s, Vec3(mid.x(), mid.y(), top - 0.3), Vec3(side, 0.15, 0.3), yaw);  // ring beam
    if (k == 3 || k == 7) continue;  // the bays facing -x and +x are the entrances
    add_block(s, Vec3(mid.x(), mid.y(), z0 + 1.2), Vec3(side - 0.2, 0.06, 0.08), yaw);  // hand rail
    add_block(s, Vec3(mid.x(), mid.y(), z0 + 0.45), Vec3(side - 0.2, 0.04, 0.5), yaw);  // lower panel
  }
  s.add(std::make_unique<Frustum>(Vec3(0, 0, top), Vec3::UnitZ(), rng.uniform(1.3, 1.8), radius + 0.8, 0.15));  // roof
  s.add(std::make_unique<Frustum>(Vec3(0, 0.6 * radius, z0 + 0.3), Vec3::UnitZ(), 0.75, 0.4, 0.4));  // round table
  return radius + 0.4;
}

// A deciduous tree: trunk, a few limbs, and a crown of overlapping leaf masses.
void add_park_tree(Scene& s, const Vec3& foot, Rng& rng) {
  const double r = rng.uniform(0.15, 0.35), h = rng.uniform(2.2, 3.5);
  s.add(std::make_unique<Frustum>(foot - Vec3(0, 0, 0.3), Vec3::UnitZ(), h + 0.3, r, 0.8 * r));
  const Vec3 crown = foot + Vec3(0, 0, h + rng.uniform(1.5, 2.5));
  const double size = rng.uniform(2.0, 3.5);
  for (int k = 0; k < 3; ++k) {
    const double a = rng.uniform(0, 2 * kPi);
    const Vec3 end = crown + Vec3(std::cos(a), std::sin(a), 0) * size * 0.6 + Vec3(0, 0, rng.uniform(-0.5, 1));
    s.add(std::make_unique<Frustum>(Frustum::cylinder(foot + Vec3(0, 0, h), end, 0.5 * r)));
  }
  for (int k = 0; k < 5; ++k) {
    const Vec3 offset{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.4, 0.8)};  // braces: in order
    s.emplace<Sphere>(crown + 0.6 * size * offset, size * rng.uniform(0.5, 0.8));
  }
}

void add_lamp(Scene& s, const Vec3& foot) {
  s.add(std::make_unique<Frustum>(Frustum::cylinder(foot - Vec3(0, 0, 0.2), foot + Vec3(0, 0, 4.0), 0.06)));
  s.emplace<Sphere>(foot + Vec3(0, 0, 4.15), 0.2);
}

// The corner of a building across the lawn: facade with floor ledges and pilasters, a hedge along it.
void add_building_corner(Scene& s, const Eigen::Vector2d& corner, double ground, Rng& rng) {
  const double height = rng.uniform(10, 14), floors = std::floor(height / 3.5);
  add_block(s, Vec3(corner.x() + 15, corner.y() - 12, ground - 0.5), Vec3(30, 24, height + 0.5));  // body to +x, -y
  for (int f = 1; f <= floors; ++f) {
    const double z = ground + f * 3.5 - 0.2;
    add_block(s, Vec3(corner.x() + 15, corner.y() + 0.1, z), Vec3(30, 0.2, 0.2));   // ledge along the north face
    add_block(s, Vec3(corner.x() - 0.1, corner.y() - 12, z), Vec3(0.2, 24, 0.2));   // and the west face
  }
  for (double x = 2; x < 30; x += rng.uniform(3.5, 4.5))
    add_block(s, Vec3(corner.x() + x, corner.y() + 0.15, ground), Vec3(0.5, 0.3, height));  // pilasters
  add_block(s, Vec3(corner.x() + 12, corner.y() + 2.2, ground - 0.3), Vec3(18, 1.0, 1.4));  // hedge
}


// The study's walk of `scans` poses or, given a drive spacing, the drive with poses that far apart.
World park(std::uint64_t seed, int scans, std::optional<double> drive_spacing) {
  Rng rng(derive_seed(seed, 0x9A4C));
  World world;
  auto terrain = lawn(rng);
  const HeightField& ground = *terrain;
  world.scene.add(std::move(terrain));
  const double z0 = ground.height(0, 0), platform = add_gazebo(world.scene, z0, rng);
  // From the west lawn through the gazebo's two entrances, then round it, the building in view.
  const std::vector<Eigen::Vector2d> path = {{-14, 2}, {-6, 0}, {6, 0}, {12, 4}, {12, 11}, {4, 14}, {-6, 12}, {-12, 6}};
  const std::vector<Eigen::Vector2d> drive = drive_spacing ? figure_eight({0, 0}, 14, 3) : std::vector<Eigen::Vector2d>{};
  const Eigen::Vector2d corner = uniform_point(rng, 18, 22, -6, -4);
  add_building_corner(world.scene, corner, ground.height(corner.x(), corner.y()), rng);
  // Benches beside the walk facing it, lamp posts across from them, trees further off.
  for (size_t i : {0, 2, 4, 5, 6}) {
    const Eigen::Vector2d u = (path[i + 1] - path[i]).normalized(), right(u.y(), -u.x());
    const Eigen::Vector2d bench = 0.5 * (path[i] + path[i + 1]) + 2.2 * right, lamp = path[i] - 1.8 * right;
    auto free = [&](const Eigen::Vector2d& p) { return p.norm() > 5 && clearance(p, path, drive) > 1.5; };
    if (free(bench)) add_bench(world.scene, Vec3(bench.x(), bench.y(), ground.height(bench.x(), bench.y())),
                               std::atan2(u.y(), u.x()));
    if (free(lamp)) add_lamp(world.scene, Vec3(lamp.x(), lamp.y(), ground.height(lamp.x(), lamp.y())));
  }
  for (int placed = 0, tries = 0; placed < 90 && tries < 8000; ++tries) {  // ETH's park is lined with trees
    const Eigen::Vector2d p = uniform_point(rng, -kHalf + 8, kHalf - 8, -kHalf + 8, kHalf - 8);
    const bool in_building = p.x() > corner.x() - 5 && p.y() < corner.y() + 5;
    if (clearance(p, path, drive) < 4 || p.norm() < 8 || in_building) continue;
    add_park_tree(world.scene, Vec3(p.x(), p.y(), ground.height(p.x(), p.y())), rng);
    ++placed;
  }
  for (int placed = 0; placed < 60;) {  // shrubs
    const Eigen::Vector2d p = uniform_point(rng, -30, 30, -25, 35);
    if (clearance(p, path, drive) < 2.5 || p.norm() < 6 || (p.x() > corner.x() - 1 && p.y() < corner.y() + 3)) continue;
    world.scene.emplace<Sphere>(Vec3(p.x(), p.y(), ground.height(p.x(), p.y()) - 0.2), rng.uniform(0.5, 1.2));
    ++placed;
  }
  world.scene.build();
  // The scanner stands on the lawn, or on the gazebo's platform when inside it.
  auto floor = [&](double x, double y) { return std::hypot(x, y) < platform ? z0 + 0.3 : ground.height(x, y); };
  world.path = drive.empty() ? walk(path, scans, 1.1, floor, 0.5, 0.03, rng) : drive_poses(drive, *drive_spacing, 1.1, floor, rng);
  return world;
}

}  // namespace

World make_park(std::uint64_t seed, int scans) { return park(seed, scans, std::nullopt); }

World drive_park(std::uint64_t seed, double spacing) { return park(seed, 0, spacing); }

}  // namespace robicp::study::sim
