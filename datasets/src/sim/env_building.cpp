// Structured environment: the ground floor of a large building, like ETH's Hauptgebaude. A hall
// with arcades all round and a gallery above, a ring of corridors around it, doors into rooms.
#include <algorithm>
#include <cmath>
#include <optional>

#include "robicp/datasets/sim/environments.hpp"
#include "robicp/datasets/sim/shapes.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Layout {
  int bays = 7, end_bays = 5;     // arcade bays along the long and short sides (odd: a gap mid-end)
  double length = 21, width = 14; // hall, x in [0, length], y in [0, width]
  double corridor = 4;            // ring corridor width
  double rooms = 4.5;             // depth of the rooms behind the corridor walls
  double floor_height = 4.5;      // corridor ceiling / gallery floor
  double roof = 10;               // hall ceiling
  double pillar = 0.7;            // square pillar side
};

Layout random_layout(Rng& rng) {
  Layout l;
  l.bays = 6 + static_cast<int>(rng.uniform(0, 3));
  l.length = l.bays * rng.uniform(2.8, 3.4);
  l.end_bays = rng.uniform() < 0.5 ? 3 : 5;
  l.width = rng.uniform(12, 15);
  l.corridor = rng.uniform(3.5, 4.5);
  l.floor_height = rng.uniform(4.2, 4.8);
  l.roof = rng.uniform(9, 11);
  l.pillar = rng.uniform(0.6, 0.8);
  return l;
}

void add_box(Scene& s, double x0, double y0, double z0, double x1, double y1, double z1) {
  s.add(std::make_unique<Box>(Box::from_corners(Vec3(x0, y0, z0), Vec3(x1, y1, z1))));
}

// The hall's edge: pillars on both levels, beams under the gallery, a balustrade on it.
void add_arcades(Scene& s, const Layout& l) {
  const double g = l.floor_height, p = l.pillar;
  auto column = [&](double x, double y) {
    add_box(s, x - p / 2, y - p / 2, 0, x + p / 2, y + p / 2, g);
    add_box(s, x - p / 3, y - p / 3, g + 0.35, x + p / 3, y + p / 3, l.roof);
  };
  for (int k = 0; k <= l.bays; ++k) {
    column(k * l.length / l.bays, 0);
    column(k * l.length / l.bays, l.width);
  }
  for (int k = 1; k < l.end_bays; ++k) {
    column(0, k * l.width / l.end_bays);
    column(l.length, k * l.width / l.end_bays);
  }
  const double b = p / 2;  // beams and balustrade follow the pillar line
  for (double y : {0.0, l.width}) {
    add_box(s, -b, y - b, g - 0.5, l.length + b, y + b, g);
    add_box(s, -b, y - 0.1, g + 0.35, l.length + b, y + 0.1, g + 1.35);
  }
  for (double x : {0.0, l.length}) {
    add_box(s, x - b, -b, g - 0.5, x + b, l.width + b, g);
    add_box(s, x - 0.1, -b, g + 0.35, x + 0.1, l.width + b, g + 1.35);
  }
}

// Floor, hall ceiling, the gallery slab over the corridor ring and the rooms' ceilings.
void add_slabs(Scene& s, const Layout& l) {
  const double c = l.corridor, r = c + l.rooms, g = l.floor_height;
  add_box(s, -r, -r, -0.3, l.length + r, l.width + r, 0);
  add_box(s, -c, -c, l.roof, l.length + c, l.width + c, l.roof + 0.3);
  for (int k = 0; k <= l.bays; ++k) {  // roof beams across the hall, one per bay
    const double x = k * l.length / l.bays;
    add_box(s, x - 0.2, -c, l.roof - 0.6, x + 0.2, l.width + c, l.roof);
  }
  add_box(s, -r, -r, g, l.length + r, 0, g + 0.35);                    // south ring + rooms
  add_box(s, -r, l.width, g, l.length + r, l.width + r, g + 0.35);     // north
  add_box(s, -r, 0, g, 0, l.width, g + 0.35);                          // west
  add_box(s, l.length, 0, g, l.length + r, l.width, g + 0.35);         // east
}

// A door leaf hinged at `hinge`, swung by 60-110 degrees from the wall direction into the room (its right).
void add_open_leaf(Scene& s, const Eigen::Vector2d& hinge, double width, double top, double wall_yaw, Rng& rng) {
  const double yaw = wall_yaw - rng.uniform(60, 110) * kPi / 180;
  const Eigen::Vector2d mid = hinge + 0.5 * width * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  add_block(s, Vec3(mid.x(), mid.y(), 0), Vec3(width, 0.05, top), yaw);
}

// A room's door: open (a gap, the leaf swung inside) or closed (a leaf recessed in the wall).
Opening add_door(Scene& s, const Eigen::Vector2d& a, const Eigen::Vector2d& u, double at, Rng& rng) {
  const Eigen::Vector2d right(u.y(), -u.x());
  const double width = rng.uniform(1.0, 1.6), top = rng.uniform(2.2, 2.6), wall_yaw = std::atan2(u.y(), u.x());
  if (rng.uniform() < 0.65) {
    add_open_leaf(s, a + at * u + 0.15 * right, width, top, wall_yaw, rng);
  } else {
    const Eigen::Vector2d mid = a + (at + width / 2) * u + 0.1 * right;
    add_block(s, Vec3(mid.x(), mid.y(), 0), Vec3(width, 0.05, top), wall_yaw);
  }
  return {at, at + width, top};
}

// One side of the corridor ring: outer wall (both levels) with a door per room, partitions between
// rooms, a table and a cabinet in each. `a`->`b` runs along the wall with the rooms on its right.
void add_rooms_along(Scene& s, const Layout& l, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rng& rng) {
  const Eigen::Vector2d u = (b - a).normalized(), right(u.y(), -u.x());
  const double length = (b - a).norm(), wall_yaw = std::atan2(u.y(), u.x());
  add_wall(s, a + l.rooms * right, b + l.rooms * right, 0, l.floor_height, 0.3);
  const int n = std::max(1, static_cast<int>(std::lround(length / 6)));
  std::vector<double> cuts = {0};
  for (int k = 1; k < n; ++k) cuts.push_back(length * k / n + rng.uniform(-0.8, 0.8));
  cuts.push_back(length);
  std::vector<Opening> doors;
  for (size_t k = 0; k < cuts.size(); ++k) {
    add_wall(s, a + cuts[k] * u, a + cuts[k] * u + l.rooms * right, 0, l.floor_height, 0.15);  // partition
    if (k + 1 == cuts.size()) break;
    const double lo = cuts[k], hi = cuts[k + 1];
    doors.push_back(add_door(s, a, u, rng.uniform(lo + 0.6, hi - 2.2), rng));
    const Eigen::Vector2d table = a + rng.uniform(lo + 1.2, hi - 1.2) * u + (l.rooms / 2 + 0.3) * right;
    add_block(s, Vec3(table.x(), table.y(), 0), Vec3(1.6, 0.8, 0.75), wall_yaw + rng.uniform(-0.3, 0.3));
    const Eigen::Vector2d shelf = a + rng.uniform(lo + 0.8, hi - 0.8) * u + (l.rooms - 0.45) * right;
    add_block(s, Vec3(shelf.x(), shelf.y(), 0), Vec3(1.0, 0.5, 2.0), wall_yaw);
  }
  add_wall(s, a, b, 0, l.roof, 0.3, doors);
}

bool near_pillar_line(const Layout& l, const Eigen::Vector2d& p) {
  return std::abs(p.x()) < 1.2 || std::abs(p.x() - l.length) < 1.2 || std::abs(p.y()) < 1.2 ||
         std::abs(p.y() - l.width) < 1.2;
}

// Free-standing things in the hall and corridors, kept off the walk and the drive.
void add_furniture(Scene& s, const Layout& l, const std::vector<Eigen::Vector2d>& path,
                   const std::vector<Eigen::Vector2d>& drive, Rng& rng) {
  const int items = 6 + static_cast<int>(rng.uniform(0, 5));
  for (int placed = 0, tries = 0; placed < items && tries < 200; ++tries) {
    const double m = l.corridor - 0.8;  // margin off the outer walls
    const Eigen::Vector2d p = uniform_point(rng, -m, l.length + m, -m, l.width + m);
    if (clearance(p, path, drive) < 1.8 || near_pillar_line(l, p)) continue;
    const double yaw = rng.uniform(0, kPi);
    const double kind = rng.uniform();
    if (kind < 0.35) add_block(s, Vec3(p.x(), p.y(), 0), Vec3(2.0, 0.08, 1.9), yaw);   // display board
    else if (kind < 0.6) add_bench(s, Vec3(p.x(), p.y(), 0), yaw);
    else if (kind < 0.8) s.add(std::make_unique<Frustum>(Frustum::cylinder({p.x(), p.y(), 0}, {p.x(), p.y(), 2.2}, 0.6)));
    else add_block(s, Vec3(p.x(), p.y(), 0), Vec3(1.8, 0.9, 0.75), yaw);               // table
    ++placed;
  }
}

// Twice: round the ring of corridors counter-clockwise from the middle of the west one, then across the hall
// through the middle of both end arcades and round the north half; the corners turned about the hall's pillars.
std::vector<Eigen::Vector2d> ring_drive(const Layout& l) {
  const double c = l.corridor, w = -c / 2, e = l.length + c / 2, s = -c / 2, n = l.width + c / 2, mid = l.width / 2;
  std::vector<Eigen::Vector2d> corners = {{w, mid}};
  for (int lap = 0; lap < 2; ++lap)
    for (const Eigen::Vector2d& p : std::vector<Eigen::Vector2d>{{w, s}, {e, s}, {e, n}, {w, n}, {w, mid}, {e, mid}, {e, n}, {w, n}})
      corners.push_back(p);
  corners.push_back({w, mid});
  return round_corners(corners, c / 2);
}

// The study's walk of `scans` poses or, given a drive spacing, the drive with poses that far apart.
World building(std::uint64_t seed, int scans, std::optional<double> drive_spacing) {
  Rng rng(derive_seed(seed, 0xB17D));
  const Layout l = random_layout(rng);
  const double c = l.corridor;
  World world;
  add_slabs(world.scene, l);
  add_arcades(world.scene, l);
  // The corridor ring's outer walls, counter-clockwise so that the rooms (on the right) lie outside.
  const Eigen::Vector2d sw(-c, -c), se(l.length + c, -c), ne(l.length + c, l.width + c), nw(-c, l.width + c);
  add_rooms_along(world.scene, l, sw, se, rng);
  add_rooms_along(world.scene, l, se, ne, rng);
  add_rooms_along(world.scene, l, ne, nw, rng);
  add_rooms_along(world.scene, l, nw, sw, rng);
  // Through the hall, out through the middle of the east arcade, round the north corridor.
  const double mid = l.width / 2, out = l.width + c / 2;
  const std::vector<Eigen::Vector2d> path = {{1.5, mid}, {l.length + c / 2, mid}, {l.length + c / 2, out},
                                             {-c / 2, out}, {-c / 2, mid}};
  const std::vector<Eigen::Vector2d> drive = drive_spacing ? ring_drive(l) : std::vector<Eigen::Vector2d>{};
  add_furniture(world.scene, l, path, drive, rng);
  world.scene.build();
  const auto flat = [](double, double) { return 0.0; };
  world.path = drive.empty() ? walk(path, scans, 1.1, flat, 0.5, 0.02, rng) : drive_poses(drive, *drive_spacing, 1.1, flat, rng);
  return world;
}

}  // namespace

World make_building(std::uint64_t seed, int scans) { return building(seed, scans, std::nullopt); }

World drive_building(std::uint64_t seed, double spacing) { return building(seed, 0, spacing); }

}  // namespace robicp::study::sim
