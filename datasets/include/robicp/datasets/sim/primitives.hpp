#pragma once
// Analytic surfaces of the simulated scenes, each with an exact (or, for the terrain, bisected)
// ray intersection and an exact distance, so scans can be checked against the geometry.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace robicp::study::sim {

using Vec3 = Eigen::Vector3d;
using Aabb = Eigen::AlignedBox3d;

struct Ray {
  Vec3 origin;
  Vec3 dir;  // unit length, so t is a distance
  Vec3 at(double t) const { return origin + t * dir; }
};

// Hits closer than this are ignored (a ray never starts on a surface, but rounding can put it there).
inline constexpr double kMinHit = 1e-9;

class Primitive {
 public:
  virtual ~Primitive() = default;
  // Distance t in (kMinHit, t_max) of the first hit along the ray, if any.
  virtual std::optional<double> intersect(const Ray& ray, double t_max) const = 0;
  // Unsigned distance from p to the surface.
  virtual double distance(const Vec3& p) const = 0;
  // Unit normal of the surface point nearest to p (outward for solids).
  virtual Vec3 normal(const Vec3& p) const = 0;
  // Axis-aligned bounds; infinite extents for an unbounded plane.
  virtual Aabb bounds() const = 0;
};

// Infinite plane {x : n.x = offset}.
class Plane : public Primitive {
 public:
  Plane(const Vec3& normal, double offset);
  std::optional<double> intersect(const Ray& ray, double t_max) const override;
  double distance(const Vec3& p) const override;
  Vec3 normal(const Vec3&) const override { return n_; }
  Aabb bounds() const override;

 private:
  Vec3 n_;
  double offset_;
};

// Solid box: centre, half extents along its own axes, rotation (box -> world).
class Box : public Primitive {
 public:
  Box(const Vec3& center, const Vec3& half, const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
  // Axis-aligned box from its corners.
  static Box from_corners(const Vec3& lo, const Vec3& hi);
  std::optional<double> intersect(const Ray& ray, double t_max) const override;
  double distance(const Vec3& p) const override;
  Vec3 normal(const Vec3& p) const override;
  Aabb bounds() const override;

 private:
  Vec3 c_, e_;
  Eigen::Matrix3d R_;
};

// Solid capped frustum along any axis: radius r0 at `base`, r1 at base + height * axis.
// r0 == r1 is a cylinder (trunk, pillar, branch); r1 == 0 a cone (roof); a tiny height a disc.
class Frustum : public Primitive {
 public:
  Frustum(const Vec3& base, const Vec3& axis, double height, double r0, double r1);
  static Frustum cylinder(const Vec3& a, const Vec3& b, double radius);
  std::optional<double> intersect(const Ray& ray, double t_max) const override;
  double distance(const Vec3& p) const override;
  Vec3 normal(const Vec3& p) const override;
  Aabb bounds() const override;

 private:
  std::optional<double> cap(const Ray& ray, double h, double r, double t_max) const;
  Vec3 base_, axis_;
  double height_, r0_, r1_;
};

class Sphere : public Primitive {
 public:
  Sphere(const Vec3& center, double radius);
  std::optional<double> intersect(const Ray& ray, double t_max) const override;
  double distance(const Vec3& p) const override;
  Vec3 normal(const Vec3& p) const override;
  Aabb bounds() const override;

 private:
  Vec3 c_;
  double r_;
};

// Uneven ground z = h(x, y) over a rectangle: a base height plus sinusoids and Gaussian bumps.
// Rays march in tiles, each with a bound on its slope and height: a tile the ray passes above is
// skipped, and inside one the steps never jump over the surface; the crossing is then bisected.
class HeightField : public Primitive {
 public:
  struct Wave { double amplitude, kx, ky, phase; };        // a sin(kx x + ky y + phase)
  struct Bump { double x, y, height, sigma; };             // height exp(-r^2 / (2 sigma^2))
  HeightField(const Eigen::AlignedBox2d& region, double base, std::vector<Wave> waves, std::vector<Bump> bumps);
  double height(double x, double y) const;
  Eigen::Vector2d gradient(double x, double y) const;
  std::optional<double> intersect(const Ray& ray, double t_max) const override;
  double distance(const Vec3& p) const override;
  Vec3 normal(const Vec3& p) const override;
  Aabb bounds() const override { return box_; }

 private:
  struct Tile {
    double slope;  // |grad h| <= slope over the tile
    double top;    // h <= top over the tile
  };
  double above(const Ray& ray, double t) const { const Vec3 p = ray.at(t); return p.z() - height(p.x(), p.y()); }
  double slope_bound(const Eigen::AlignedBox2d& tile) const;
  void build_tiles();
  Eigen::Vector2i tile_of(const Vec3& p) const;
  double tile_exit(const Ray& ray, const Eigen::Vector2i& tile) const;
  std::optional<double> march(const Ray& ray, double t, double t_out, double slope, double& f) const;
  double refine(const Ray& ray, double a, double fa, double b, double fb) const;

  std::vector<Wave> waves_;
  std::vector<Bump> bumps_;
  double base_;
  Aabb box_;
  double tile_size_ = 1;
  Eigen::Vector2i tiles_ = Eigen::Vector2i::Ones();
  std::vector<Tile> tile_;
};

// Parameter interval [t0, t1] where the ray is inside the box, if not empty.
std::optional<std::pair<double, double>> clip(const Ray& ray, const Aabb& box);

}  // namespace robicp::study::sim
