#include "robicp/datasets/sim/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robicp::study::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-12;

bool valid(double t, double t_max) { return t > kMinHit && t < t_max; }

// Smallest root of a t^2 + b t + c in (kMinHit, t_max) that passes `accept`.
template <typename Accept>
std::optional<double> first_root(double a, double b, double c, double t_max, Accept accept) {
  double roots[2];
  int n = 0;
  if (std::abs(a) < kTiny) {
    if (std::abs(b) < kTiny) return std::nullopt;
    roots[n++] = -c / b;
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return std::nullopt;
    // The numerically stable pair of roots (no cancellation).
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    roots[n++] = q / a;
    if (std::abs(q) > kTiny) roots[n++] = c / q;
    if (n == 2 && roots[1] < roots[0]) std::swap(roots[0], roots[1]);
  }
  for (int i = 0; i < n; ++i)
    if (valid(roots[i], t_max) && accept(roots[i])) return roots[i];
  return std::nullopt;
}

std::optional<double> nearer(std::optional<double> a, std::optional<double> b) {
  if (!a) return b;
  if (!b) return a;
  return std::min(*a, *b);
}

// Distance from p to segment [a, b] in the plane.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// Any unit vector perpendicular to v.
Vec3 perpendicular(const Vec3& v) { return v.unitOrthogonal(); }

}  // namespace

std::optional<std::pair<double, double>> clip(const Ray& ray, const Aabb& box) {
  double t0 = -kInf, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ray.dir[i]) < kTiny) {
      if (ray.origin[i] < box.min()[i] || ray.origin[i] > box.max()[i]) return std::nullopt;
      continue;
    }
    double a = (box.min()[i] - ray.origin[i]) / ray.dir[i], b = (box.max()[i] - ray.origin[i]) / ray.dir[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return std::nullopt;
  return std::make_pair(t0, t1);
}

// ---- Plane ----
Plane::Plane(const Vec3& normal, double offset) : n_(normal.normalized()), offset_(offset / normal.norm()) {}

std::optional<double> Plane::intersect(const Ray& ray, double t_max) const {
  const double denom = n_.dot(ray.dir);
  if (std::abs(denom) < kTiny) return std::nullopt;
  const double t = (offset_ - n_.dot(ray.origin)) / denom;
  return valid(t, t_max) ? std::optional<double>(t) : std::nullopt;
}

double Plane::distance(const Vec3& p) const { return std::abs(n_.dot(p) - offset_); }

Aabb Plane::bounds() const { return Aabb(Vec3::Constant(-kInf), Vec3::Constant(kInf)); }

// ---- Box ----
Box::Box(const Vec3& center, const Vec3& half, const Eigen::Matrix3d& rotation)
    : c_(center), e_(half), R_(rotation) {}

Box Box::from_corners(const Vec3& lo, const Vec3& hi) { return Box(0.5 * (lo + hi), 0.5 * (hi - lo)); }

std::optional<double> Box::intersect(const Ray& ray, double t_max) const {
  const Ray local{R_.transpose() * (ray.origin - c_), R_.transpose() * ray.dir};
  const auto span = clip(local, Aabb(-e_, e_));
  if (!span) return std::nullopt;
  // From outside the first face; from inside (never for a scanner, but exact anyway) the exit face.
  if (valid(span->first, t_max)) return span->first;
  if (valid(span->second, t_max)) return span->second;
  return std::nullopt;
}

double Box::distance(const Vec3& p) const {
  const Vec3 q = (R_.transpose() * (p - c_)).cwiseAbs() - e_;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0 ? outside : -q.maxCoeff();
}

Vec3 Box::normal(const Vec3& p) const {
  const Vec3 local = R_.transpose() * (p - c_);
  const Vec3 q = local.cwiseAbs() - e_;
  int axis = 0;
  q.maxCoeff(&axis);  // the face nearest to p (or the one p is beyond)
  Vec3 n = Vec3::Zero();
  n[axis] = local[axis] < 0 ? -1 : 1;
  return R_ * n;
}

Aabb Box::bounds() const {
  const Vec3 ext = R_.cwiseAbs() * e_;
  return Aabb(c_ - ext, c_ + ext);
}

// ---- Frustum ----
Frustum::Frustum(const Vec3& base, const Vec3& axis, double height, double r0, double r1)
    : base_(base), axis_(axis.normalized()), height_(height), r0_(r0), r1_(r1) {}

Frustum Frustum::cylinder(const Vec3& a, const Vec3& b, double radius) {
  return Frustum(a, b - a, (b - a).norm(), radius, radius);
}

std::optional<double> Frustum::cap(const Ray& ray, double h, double r, double t_max) const {
  const double hd = ray.dir.dot(axis_);
  if (std::abs(hd) < kTiny || r <= 0) return std::nullopt;
  const double t = (h - (ray.origin - base_).dot(axis_)) / hd;
  if (!valid(t, t_max)) return std::nullopt;
  const Vec3 w = ray.at(t) - base_;
  return (w - w.dot(axis_) * axis_).squaredNorm() <= r * r ? std::optional<double>(t) : std::nullopt;
}

std::optional<double> Frustum::intersect(const Ray& ray, double t_max) const {
  // Side: |radial(t)| = r0 + k h(t), with h and the radial vector linear in t.
  const double k = (r1_ - r0_) / height_;
  const Vec3 w = ray.origin - base_;
  const double h0 = w.dot(axis_), hd = ray.dir.dot(axis_);
  const Vec3 q0 = w - h0 * axis_, qd = ray.dir - hd * axis_;
  const double R0 = r0_ + k * h0, Rd = k * hd;
  auto on_side = [&](double t) {
    const double h = h0 + hd * t;
    return h >= 0 && h <= height_ && R0 + Rd * t >= 0;  // not the mirrored nappe of a cone
  };
  const auto side = first_root(qd.squaredNorm() - Rd * Rd, 2 * (q0.dot(qd) - R0 * Rd), q0.squaredNorm() - R0 * R0,
                               t_max, on_side);
  return nearer(side, nearer(cap(ray, 0, r0_, t_max), cap(ray, height_, r1_, t_max)));
}

double Frustum::distance(const Vec3& p) const {
  // By symmetry, the nearest surface point lies in p's half-plane (h, rho): three segments.
  const Vec3 w = p - base_;
  const double h = w.dot(axis_);
  const Eigen::Vector2d q(h, (w - h * axis_).norm());
  const Eigen::Vector2d a(0, 0), b(0, r0_), c(height_, r1_), d(height_, 0);
  return std::min({segment_distance(q, a, b), segment_distance(q, b, c), segment_distance(q, c, d)});
}

Vec3 Frustum::normal(const Vec3& p) const {
  const Vec3 w = p - base_;
  const double h = w.dot(axis_);
  const Vec3 radial = w - h * axis_;
  const double rho = radial.norm();
  const Eigen::Vector2d q(h, rho), b(0, r0_), c(height_, r1_);
  const double bottom = segment_distance(q, {0, 0}, b), top = segment_distance(q, c, {height_, 0});
  const double side = segment_distance(q, b, c);
  if (bottom <= side && bottom <= top) return -axis_;
  if (top <= side) return axis_;
  const Vec3 u = rho > kTiny ? Vec3(radial / rho) : perpendicular(axis_);
  return (height_ * u - (r1_ - r0_) * axis_).normalized();
}

Aabb Frustum::bounds() const {
  // A disc of radius r with normal a extends r sqrt(1 - a_i^2) along world axis i.
  const Vec3 spread = (Vec3::Ones() - axis_.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Vec3 top = base_ + height_ * axis_;
  Aabb box(base_ - r0_ * spread, base_ + r0_ * spread);
  box.extend(Aabb(top - r1_ * spread, top + r1_ * spread));
  return box;
}

// ---- Sphere ----
Sphere::Sphere(const Vec3& center, double radius) : c_(center), r_(radius) {}

std::optional<double> Sphere::intersect(const Ray& ray, double t_max) const {
  const Vec3 w = ray.origin - c_;
  return first_root(1.0, 2 * w.dot(ray.dir), w.squaredNorm() - r_ * r_, t_max, [](double) { return true; });
}

double Sphere::distance(const Vec3& p) const { return std::abs((p - c_).norm() - r_); }

Vec3 Sphere::normal(const Vec3& p) const {
  const Vec3 w = p - c_;
  return w.norm() > kTiny ? Vec3(w.normalized()) : Vec3::UnitZ();
}

Aabb Sphere::bounds() const { return Aabb(c_ - Vec3::Constant(r_), c_ + Vec3::Constant(r_)); }

}  // namespace robicp::study::sim
