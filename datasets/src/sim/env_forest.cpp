// Unstructured environment: a mixed forest like ETH's Wood Summer. Uneven ground, dense tapered
// trunks with branches and leaf masses, undergrowth, saplings and fallen logs, a winding trail.
#include <cmath>
#include <optional>

#include "robicp/datasets/sim/environments.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalf = 45;  // the forest spans [-kHalf, kHalf]^2: the trail plus the range around it

std::unique_ptr<HeightField> forest_floor(Rng& rng) {
  std::vector<HeightField::Wave> waves = random_waves(rng, 4, 10, 35, 0.2, 0.5);
  const double slope_dir = rng.uniform(0, 2 * kPi), k = 2 * kPi / 200;  // a gentle hillside
  waves.push_back({3.0, k * std::cos(slope_dir), k * std::sin(slope_dir), 0});
  std::vector<HeightField::Bump> bumps;
  for (int i = 0; i < 8; ++i)  // hummocks and hollows
    bumps.push_back({rng.uniform(-25, 25), rng.uniform(-25, 25), rng.uniform(-0.8, 1.0), rng.uniform(1.5, 5)});
  const Eigen::AlignedBox2d region(Eigen::Vector2d(-kHalf, -kHalf), Eigen::Vector2d(kHalf, kHalf));
  return std::make_unique<HeightField>(region, 0.0, waves, bumps);
}

Vec3 direction(double azimuth, double elevation) {
  return Vec3(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

// A tapered, slightly leaning trunk with branches along it and leaf masses in its upper third.
void add_tree(Scene& s, const Vec3& foot, Rng& rng) {
  const double r = 0.08 + 0.25 * std::pow(rng.uniform(), 2), h = 10 + 45 * r + rng.uniform(-2, 2);
  const double lean_azimuth = rng.uniform(0, 2 * kPi), lean = rng.uniform(0, 0.07);
  const Vec3 axis = direction(lean_azimuth, kPi / 2 - lean);
  s.add(std::make_unique<Frustum>(foot - 0.3 * axis, axis, h + 0.3, r, 0.25 * r));
  const int branches = 3 + static_cast<int>(rng.uniform(0, 6));
  for (int b = 0; b < branches; ++b) {
    const double at = rng.uniform(2.0, 0.9 * h), length = rng.uniform(0.8, 3.5) * (1.2 - at / h);
    const double br = std::max(0.02, r * rng.uniform(0.15, 0.3) * (1.1 - at / h));
    const double azimuth = rng.uniform(0, 2 * kPi), elevation = rng.uniform(-0.2, 0.8);
    s.add(std::make_unique<Frustum>(foot + at * axis, direction(azimuth, elevation), length, br, 0.3 * br));
  }
  const int leaves = 2 + static_cast<int>(rng.uniform(0, 4));
  for (int l = 0; l < leaves; ++l) {
    const double at = rng.uniform(0.65, 1.0) * h, out = rng.uniform(0.3, 2.0), azimuth = rng.uniform(0, 2 * kPi);
    s.emplace<Sphere>(foot + at * axis + out * direction(azimuth, 0), rng.uniform(0.7, 1.6));
  }
}

// Trees by dart throwing: at least `spacing` apart and `keep_off` the trail and the drive.
std::vector<Eigen::Vector2d> tree_sites(const std::vector<Eigen::Vector2d>& trail, const std::vector<Eigen::Vector2d>& drive,
                                        int count, double spacing, double keep_off, Rng& rng) {
  std::vector<Eigen::Vector2d> sites;
  for (int tries = 0; static_cast<int>(sites.size()) < count && tries < 50 * count; ++tries) {
    const Eigen::Vector2d p = uniform_point(rng, -kHalf + 1, kHalf - 1, -kHalf + 1, kHalf - 1);
    if (clearance(p, trail, drive) < keep_off) continue;
    bool free = true;
    for (const auto& q : sites) free = free && (p - q).squaredNorm() > spacing * spacing;
    if (free) sites.push_back(p);
  }
  return sites;
}

// Bushes, saplings, stumps and fallen logs between the trees, none on the trail or the drive.
void add_undergrowth(Scene& s, const HeightField& g, const std::vector<Eigen::Vector2d>& trail,
                     const std::vector<Eigen::Vector2d>& drive, Rng& rng) {
  auto ground = [&](const Eigen::Vector2d& p) { return Vec3(p.x(), p.y(), g.height(p.x(), p.y())); };
  auto site = [&](double keep_off) {
    for (;;) {
      const Eigen::Vector2d p = uniform_point(rng, -kHalf + 1, kHalf - 1, -kHalf + 1, kHalf - 1);
      if (clearance(p, trail, drive) > keep_off) return p;
    }
  };
  for (int i = 0; i < 250; ++i) {  // shrubs
    const Vec3 centre = ground(site(1.5)) - Vec3(0, 0, 0.1);
    s.emplace<Sphere>(centre, rng.uniform(0.3, 0.8));
  }
  for (int i = 0; i < 250; ++i) {  // saplings
    const Vec3 foot = ground(site(1.0));
    const double azimuth = rng.uniform(0, 2 * kPi), lean = rng.uniform(0, 0.2);
    const double height = rng.uniform(1, 3), r = rng.uniform(0.015, 0.04);
    const Vec3 axis = direction(azimuth, kPi / 2 - lean);
    s.add(std::make_unique<Frustum>(foot - 0.2 * axis, axis, height, r, 0.01));
  }
  for (int i = 0; i < 40; ++i) {  // stumps
    const Vec3 foot = ground(site(1.0));
    const double r = rng.uniform(0.15, 0.35), height = rng.uniform(0.4, 0.8);
    s.add(std::make_unique<Frustum>(foot - Vec3(0, 0, 0.3), Vec3::UnitZ(), height, r, 0.8 * r));
  }
  for (int i = 0; i < 25; ++i) {  // fallen logs
    const Eigen::Vector2d a = site(2.0), dir = direction(rng.uniform(0, 2 * kPi), 0).head<2>();
    const Eigen::Vector2d b = a + rng.uniform(3, 8) * dir;
    if (clearance(0.5 * (a + b), trail, drive) < 2 || clearance(b, trail, drive) < 2) continue;
    const double r = rng.uniform(0.1, 0.3);
    const Vec3 lift(0, 0, r - 0.1);  // resting on the ground, slightly sunk
    s.add(std::make_unique<Frustum>(Frustum::cylinder(ground(a) + lift, ground(b) + lift, r)));
  }
}


// The study's walk of `scans` poses or, given a drive spacing, the drive with poses that far apart.
World forest(std::uint64_t seed, int scans, std::optional<double> drive_spacing) {
  Rng rng(derive_seed(seed, 0xF0E5));
  World world;
  auto floor = forest_floor(rng);
  const HeightField& g = *floor;
  world.scene.add(std::move(floor));
  // A winding trail from south-west to north-east.
  std::vector<Eigen::Vector2d> trail;
  for (int k = 0; k <= 6; ++k) trail.emplace_back(-18 + 6 * k, -9 + 3 * k + rng.uniform(-3, 3));
  const std::vector<Eigen::Vector2d> drive = drive_spacing ? figure_eight({0, 0}, 14, 3) : std::vector<Eigen::Vector2d>{};
  for (const auto& p : tree_sites(trail, drive, 800, 1.6, 1.5, rng))
    add_tree(world.scene, Vec3(p.x(), p.y(), g.height(p.x(), p.y())), rng);
  add_undergrowth(world.scene, g, trail, drive, rng);
  world.scene.build();
  const auto ground = [&](double x, double y) { return g.height(x, y); };
  world.path = drive.empty() ? walk(trail, scans, 1.1, ground, 0.5, 0.05, rng) : drive_poses(drive, *drive_spacing, 1.1, ground, rng);
  return world;
}

}  // namespace

World make_forest(std::uint64_t seed, int scans) { return forest(seed, scans, std::nullopt); }

World drive_forest(std::uint64_t seed, double spacing) { return forest(seed, 0, spacing); }

}  // namespace robicp::study::sim
