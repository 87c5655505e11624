#pragma once
// A scene: a list of primitives and a uniform grid over them, so a ray only tests the primitives
// of the cells it crosses. Casting is const and thread-safe once build() has run.
#include <memory>
#include <optional>
#include <vector>

#include "robicp/datasets/sim/primitives.hpp"

namespace robicp::study::sim {

class Scene {
 public:
  struct Hit {
    double t;
    int primitive;
  };

  // Adds a primitive; the grid is stale until build().
  template <typename P, typename... Args>
  void emplace(Args&&... args) {
    add(std::make_unique<P>(std::forward<Args>(args)...));
  }
  void add(std::unique_ptr<Primitive> primitive);
  // Sorts the primitives into the grid. Call once after the last add.
  void build();

  // First hit along the ray closer than t_max. Throws robicp::Error if build() has not run.
  std::optional<Hit> cast(const Ray& ray, double t_max) const;
  // Distance from p to the nearest surface of any primitive (brute force: for checks, not hot loops).
  double distance(const Vec3& p) const;

  int size() const { return static_cast<int>(primitives_.size()); }
  const Primitive& primitive(int i) const { return *primitives_[static_cast<size_t>(i)]; }
  // Bounds of the gridded (finite, not scene-wide) primitives.
  const Aabb& grid_bounds() const { return box_; }

 private:
  int cell_index(const Eigen::Vector3i& c) const { return (c.z() * dims_.y() + c.y()) * dims_.x() + c.x(); }
  Eigen::Vector3i cell_of(const Vec3& p) const;
  std::vector<int> classify();  // fills global_, returns the gridded primitives
  void size_grid(size_t gridded);
  void fill_cells(const std::vector<int>& gridded);
  void cast_grid(const Ray& ray, std::optional<Hit>& best, double& t_max) const;

  std::vector<std::unique_ptr<Primitive>> primitives_;
  std::vector<int> global_;  // unbounded or scene-wide primitives (planes, terrain): tested for every ray
  std::vector<int> cell_start_, cell_items_;  // CSR layout: cell c holds items [start[c], start[c+1])
  Aabb box_;
  Vec3 cell_size_ = Vec3::Ones();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  bool built_ = false;
};

}  // namespace robicp::study::sim
