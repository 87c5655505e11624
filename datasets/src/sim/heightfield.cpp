// The height field: terrain evaluation, per-tile bounds, and the tiled ray march.
#include <algorithm>
#include <cmath>
#include <limits>

#include "robicp/datasets/sim/primitives.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-12;
// Bumps are cut off at 6 sigma (squared: 36), where they are below 1e-8 of their height: the
// terrain then costs a few sines per point wherever it is evaluated.
constexpr double kBumpReach = 36;

bool valid(double t, double t_max) { return t > kMinHit && t < t_max; }

}  // namespace

HeightField::HeightField(const Eigen::AlignedBox2d& region, double base, std::vector<Wave> waves,
                         std::vector<Bump> bumps)
    : waves_(std::move(waves)), bumps_(std::move(bumps)), base_(base) {
  double lo = base, hi = base;
  for (const Wave& w : waves_) {
    lo -= std::abs(w.amplitude);
    hi += std::abs(w.amplitude);
  }
  for (const Bump& b : bumps_) (b.height < 0 ? lo : hi) += b.height;
  box_ = Aabb(Vec3(region.min().x(), region.min().y(), lo), Vec3(region.max().x(), region.max().y(), hi));
  build_tiles();
}

double HeightField::height(double x, double y) const {
  double z = base_;
  for (const Wave& w : waves_) z += w.amplitude * std::sin(w.kx * x + w.ky * y + w.phase);
  for (const Bump& b : bumps_) {
    const double r2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y);
    if (r2 < kBumpReach * b.sigma * b.sigma) z += b.height * std::exp(-0.5 * r2 / (b.sigma * b.sigma));
  }
  return z;
}

Eigen::Vector2d HeightField::gradient(double x, double y) const {
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (const Wave& w : waves_) g += w.amplitude * std::cos(w.kx * x + w.ky * y + w.phase) * Eigen::Vector2d(w.kx, w.ky);
  for (const Bump& b : bumps_) {
    const Eigen::Vector2d d(x - b.x, y - b.y);
    const double s2 = b.sigma * b.sigma;
    if (d.squaredNorm() < kBumpReach * s2) g -= b.height * std::exp(-0.5 * d.squaredNorm() / s2) / s2 * d;
  }
  return g;
}

double HeightField::slope_bound(const Eigen::AlignedBox2d& tile) const {
  double slope = 0;
  for (const Wave& w : waves_) slope += std::abs(w.amplitude) * std::hypot(w.kx, w.ky);
  // A bump's slope is |height| / sigma * u exp(-u^2 / 2) at u = r / sigma: rises up to u = 1, then falls.
  for (const Bump& b : bumps_) {
    const Eigen::Vector2d c(b.x, b.y);
    const double r_min = tile.exteriorDistance(c);
    double r_max = 0;
    for (int k = 0; k < 4; ++k)
      r_max = std::max(r_max, (tile.corner(static_cast<Eigen::AlignedBox2d::CornerType>(k)) - c).norm());
    const double u = std::clamp(1.0, r_min / b.sigma, r_max / b.sigma);
    slope += std::abs(b.height) / b.sigma * u * std::exp(-0.5 * u * u);
  }
  return slope;
}

void HeightField::build_tiles() {
  const Eigen::Vector2d lo = box_.min().head<2>(), extent = box_.sizes().head<2>();
  tile_size_ = std::max({1.0, extent.x() / 256, extent.y() / 256});
  tiles_ = (extent / tile_size_).array().ceil().cast<int>().max(1);
  tile_.resize(static_cast<size_t>(tiles_.prod()));
  for (int j = 0; j < tiles_.y(); ++j)
    for (int i = 0; i < tiles_.x(); ++i) {
      const Eigen::Vector2d a = lo + tile_size_ * Eigen::Vector2d(i, j);
      const Eigen::AlignedBox2d box(a, a + Eigen::Vector2d::Constant(tile_size_));
      const Eigen::Vector2d c = box.center();
      const double slope = slope_bound(box);
      // |h(p) - h(c)| <= slope * |p - c| on the (convex) tile.
      tile_[static_cast<size_t>(j * tiles_.x() + i)] = {slope, height(c.x(), c.y()) + slope * tile_size_ * std::sqrt(0.5)};
    }
}

Eigen::Vector2i HeightField::tile_of(const Vec3& p) const {
  const Eigen::Vector2d u = (p.head<2>() - box_.min().head<2>()) / tile_size_;
  return u.array().floor().cast<int>().max(0).min(tiles_.array() - 1);
}

double HeightField::tile_exit(const Ray& ray, const Eigen::Vector2i& tile) const {
  double t = kInf;
  for (int i = 0; i < 2; ++i) {
    if (std::abs(ray.dir[i]) < kTiny) continue;
    const double edge = box_.min()[i] + tile_size_ * (tile[i] + (ray.dir[i] > 0 ? 1 : 0));
    t = std::min(t, (edge - ray.origin[i]) / ray.dir[i]);
  }
  return t;
}

// The crossing inside a bracket (above at a, at or below at b), by the Illinois variant of false
// position: converges like the secant method yet keeps the bracket.
double HeightField::refine(const Ray& ray, double a, double fa, double b, double fb) const {
  for (int side = 0, i = 0; i < 60 && b - a > 1e-6; ++i) {
    const double t = (a * fb - b * fa) / (fb - fa), ft = above(ray, t);
    if (ft > 0) {
      a = t, fa = ft;
      if (side == +1) fb *= 0.5;
      side = +1;
    } else {
      b = t, fb = ft;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
  }
  return b;
}

// Looks for the first downward crossing in [t, t_out], where `slope` bounds |grad h|. `f` is z - h
// at t on entry and at t_out on return.
std::optional<double> HeightField::march(const Ray& ray, double t, double t_out, double slope, double& f) const {
  // |d/dt (z - h)| <= k, so a step of (z - h) / k never jumps over the surface; the minimum step
  // only risks missing a grazing clip thinner than it.
  const double k = std::abs(ray.dir.z()) + slope * ray.dir.head<2>().norm() + kTiny;
  constexpr double kMinStep = 0.02;
  while (t < t_out) {
    const double t_next = std::min(t_out, t + std::max(f / k, kMinStep));
    const double f_next = above(ray, t_next);
    if (f > 0 && f_next <= 0) return refine(ray, t, f, t_next, f_next);
    t = t_next;
    f = f_next;
  }
  return std::nullopt;
}

std::optional<double> HeightField::intersect(const Ray& ray, double t_max) const {
  const auto span = clip(ray, box_);
  if (!span) return std::nullopt;
  double t = std::max(span->first, kMinHit);
  const double t_end = std::min(span->second, t_max);
  double f = std::numeric_limits<double>::quiet_NaN();  // z - h at t, once evaluated
  while (t < t_end) {
    const Eigen::Vector2i id = tile_of(ray.at(t));
    const Tile& tile = tile_[static_cast<size_t>(id.y() * tiles_.x() + id.x())];
    const double t_out = std::min(t_end, std::max(tile_exit(ray, id), t) + 1e-9);
    // The ray's height is linear in t: over the tile it is lowest at one end.
    if (std::min(ray.at(t).z(), ray.at(t_out).z()) <= tile.top) {
      if (std::isnan(f)) f = above(ray, t);
      if (auto hit = march(ray, t, t_out, tile.slope, f)) return valid(*hit, t_max) ? hit : std::nullopt;
    } else {
      f = std::numeric_limits<double>::quiet_NaN();  // skipped: above the tile, not evaluated
    }
    t = t_out;
  }
  return std::nullopt;
}

double HeightField::distance(const Vec3& p) const {
  // First-order distance: exact for a locally planar surface, off by O(d^2 * curvature) otherwise.
  const Eigen::Vector2d g = gradient(p.x(), p.y());
  return std::abs(p.z() - height(p.x(), p.y())) / std::sqrt(1 + g.squaredNorm());
}

Vec3 HeightField::normal(const Vec3& p) const {
  const Eigen::Vector2d g = gradient(p.x(), p.y());
  return Vec3(-g.x(), -g.y(), 1).normalized();
}

}  // namespace robicp::study::sim
