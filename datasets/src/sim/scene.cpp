#include "robicp/datasets/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robicp/error.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A primitive covering more than this fraction of the scene's ground area would sit in most cells;
// testing it once per ray is cheaper (and the terrain's ray march must not be repeated per cell).
constexpr double kGlobalAreaFraction = 0.25;

double ground_area(const Aabb& b) { return (b.max().x() - b.min().x()) * (b.max().y() - b.min().y()); }

}  // namespace

void Scene::add(std::unique_ptr<Primitive> primitive) {
  primitives_.push_back(std::move(primitive));
  built_ = false;
}

Eigen::Vector3i Scene::cell_of(const Vec3& p) const {
  const Vec3 c = ((p - box_.min()).array() / cell_size_.array()).floor();
  return c.cast<int>().cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
}

void Scene::build() {
  const std::vector<int> gridded = classify();
  size_grid(gridded.size());
  fill_cells(gridded);
  built_ = true;
}

std::vector<int> Scene::classify() {
  Aabb all;
  for (const auto& p : primitives_)
    if (p->bounds().min().allFinite() && p->bounds().max().allFinite()) all.extend(p->bounds());
  global_.clear();
  std::vector<int> gridded;
  box_.setEmpty();
  for (int i = 0; i < size(); ++i) {
    const Aabb b = primitive(i).bounds();
    const bool finite = b.min().allFinite() && b.max().allFinite();
    if (!finite || ground_area(b) > kGlobalAreaFraction * ground_area(all)) {
      global_.push_back(i);
    } else {
      gridded.push_back(i);
      box_.extend(b);
    }
  }
  if (gridded.empty()) box_ = Aabb(Vec3::Zero(), Vec3::Ones());
  box_.extend(box_.max() + Vec3::Constant(1e-6));  // give flat scenes a thickness
  return gridded;
}

void Scene::size_grid(size_t gridded) {
  // About four cells per primitive, never finer than 25 cm, at most 256 cells along an axis.
  const Vec3 extent = box_.sizes();
  const double per_cell = 4.0 * static_cast<double>(std::max<size_t>(gridded, 1));
  const double cell = std::max(0.25, std::cbrt(extent.prod() / per_cell));
  for (int i = 0; i < 3; ++i) {
    dims_[i] = std::clamp(static_cast<int>(std::ceil(extent[i] / cell)), 1, 256);
    cell_size_[i] = extent[i] / dims_[i];
  }
}

void Scene::fill_cells(const std::vector<int>& gridded) {
  // Count, prefix-sum, fill: one flat array holds every cell's primitive list.
  const size_t n_cells = static_cast<size_t>(dims_.prod());
  auto for_each_cell = [&](int i, auto&& f) {
    const Aabb b = primitive(i).bounds();
    const Eigen::Vector3i lo = cell_of(b.min()), hi = cell_of(b.max());
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) f(static_cast<size_t>(cell_index({x, y, z})));
  };
  cell_start_.assign(n_cells + 1, 0);
  for (int i : gridded) for_each_cell(i, [&](size_t c) { ++cell_start_[c + 1]; });
  for (size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(static_cast<size_t>(cell_start_.back()));
  std::vector<int> cursor(cell_start_.begin(), cell_start_.end() - 1);
  for (int i : gridded) for_each_cell(i, [&](size_t c) { cell_items_[static_cast<size_t>(cursor[c]++)] = i; });
}

void Scene::cast_grid(const Ray& ray, std::optional<Hit>& best, double& t_max) const {
  const auto span = clip(ray, box_);
  if (!span || span->second < 0 || span->first > t_max) return;
  const double t_enter = std::max(span->first, 0.0);
  // Amanatides-Woo traversal: next boundary crossing along each axis.
  Eigen::Vector3i cell = cell_of(ray.at(t_enter));
  Eigen::Vector3i step;
  Vec3 t_next, t_delta;
  for (int i = 0; i < 3; ++i) {
    if (ray.dir[i] > 0) {
      step[i] = 1;
      t_next[i] = (box_.min()[i] + (cell[i] + 1) * cell_size_[i] - ray.origin[i]) / ray.dir[i];
      t_delta[i] = cell_size_[i] / ray.dir[i];
    } else if (ray.dir[i] < 0) {
      step[i] = -1;
      t_next[i] = (box_.min()[i] + cell[i] * cell_size_[i] - ray.origin[i]) / ray.dir[i];
      t_delta[i] = -cell_size_[i] / ray.dir[i];
    } else {
      step[i] = 0;
      t_next[i] = kInf;
      t_delta[i] = kInf;
    }
  }
  const double t_exit_grid = std::min(span->second, t_max);
  for (;;) {
    const size_t c = static_cast<size_t>(cell_index(cell));
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const int i = cell_items_[static_cast<size_t>(k)];
      if (auto t = primitives_[static_cast<size_t>(i)]->intersect(ray, t_max)) {
        best = Hit{*t, i};
        t_max = *t;
      }
    }
    int axis = 0;
    t_next.minCoeff(&axis);
    // A hit inside this cell cannot be beaten by a later cell.
    if (t_next[axis] >= std::min(t_max, t_exit_grid)) return;
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= dims_[axis]) return;
    t_next[axis] += t_delta[axis];
  }
}

std::optional<Scene::Hit> Scene::cast(const Ray& ray, double t_max) const {
  if (!built_) throw Error("sim::Scene::cast: build() the scene after adding primitives");
  std::optional<Hit> best;
  cast_grid(ray, best, t_max);
  // Scene-wide primitives last: the terrain march then stops at the nearest object hit so far.
  for (int i : global_)
    if (auto t = primitives_[static_cast<size_t>(i)]->intersect(ray, t_max)) {
      best = Hit{*t, i};
      t_max = *t;
    }
  return best;
}

double Scene::distance(const Vec3& p) const {
  double d = kInf;
  for (const auto& prim : primitives_) d = std::min(d, prim->distance(p));
  return d;
}

}  // namespace robicp::study::sim
