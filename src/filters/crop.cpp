#include "robicp/filters/crop.hpp"

#include <cmath>
#include <memory>

#include "keep_if.hpp"

namespace robicp {

MaxDistFilter::MaxDistFilter(int dim, double max_dist) : dim_(dim), max_dist_(max_dist) {}

void MaxDistFilter::apply(PointCloud& cloud, Rng&) const {
  const Matrix3Xf& p = cloud.points;
  if (dim_ < 0)
    keep_if(cloud, [&](Index i) { return p.col(i).cast<double>().norm() < std::abs(max_dist_); });
  else
    keep_if(cloud, [&](Index i) { return p(dim_, i) < max_dist_; });
}

MinDistFilter::MinDistFilter(int dim, double min_dist) : dim_(dim), min_dist_(min_dist) {}

void MinDistFilter::apply(PointCloud& cloud, Rng&) const {
  const Matrix3Xf& p = cloud.points;
  if (dim_ < 0)
    keep_if(cloud, [&](Index i) { return p.col(i).cast<double>().norm() > std::abs(min_dist_); });
  else
    keep_if(cloud, [&](Index i) { return p(dim_, i) > min_dist_; });
}

BoundingBoxFilter::BoundingBoxFilter(Eigen::Vector3d min, Eigen::Vector3d max, bool remove_inside)
    : min_(min), max_(max), remove_inside_(remove_inside) {}

void BoundingBoxFilter::apply(PointCloud& cloud, Rng&) const {
  keep_if(cloud, [&](Index i) {
    const Eigen::Vector3d p = cloud.points.col(i).cast<double>();
    const bool inside = (p.array() > min_.array()).all() && (p.array() < max_.array()).all();
    return inside != remove_inside_;
  });
}

void RemoveNaNFilter::apply(PointCloud& cloud, Rng&) const {
  const bool normals = cloud.has_normals();
  keep_if(cloud, [&](Index i) { return cloud.points.col(i).allFinite() && !(normals && cloud.normals.col(i).hasNaN()); });
}

ModuleSpec MaxDistFilter::spec() {
  return {"MaxDistDataPointsFilter",
          "Subsampling: keeps points nearer than maxDist to the origin (dim -1) or below it on axis dim",
          {int_param("dim", -1, "axis: x 0, y 1, z 2, or -1 for the distance to the origin", -1, 2),
           double_param("maxDist", 1, "maximum distance or coordinate (m; its absolute value for dim -1)")}};
}

std::unique_ptr<DataFilter> MaxDistFilter::create(const Params& p) {
  return std::make_unique<MaxDistFilter>(static_cast<int>(p.get_int("dim")), p.get_double("maxDist"));
}

ModuleSpec MinDistFilter::spec() {
  return {"MinDistDataPointsFilter",
          "Subsampling: keeps points farther than minDist from the origin (dim -1) or above it on axis dim",
          {int_param("dim", -1, "axis: x 0, y 1, z 2, or -1 for the distance to the origin", -1, 2),
           double_param("minDist", 1, "minimum distance or coordinate (m; its absolute value for dim -1)")}};
}

std::unique_ptr<DataFilter> MinDistFilter::create(const Params& p) {
  return std::make_unique<MinDistFilter>(static_cast<int>(p.get_int("dim")), p.get_double("minDist"));
}

ModuleSpec BoundingBoxFilter::spec() {
  return {"BoundingBoxDataPointsFilter",
          "Subsampling: removes the points inside (or outside) an axis-aligned box",
          {double_param("xMin", -1, "box minimum along x"), double_param("xMax", 1, "box maximum along x"),
           double_param("yMin", -1, "box minimum along y"), double_param("yMax", 1, "box maximum along y"),
           double_param("zMin", -1, "box minimum along z"), double_param("zMax", 1, "box maximum along z"),
           bool_param("removeInside", true, "remove the points inside (1) or outside (0) the box")}};
}

std::unique_ptr<DataFilter> BoundingBoxFilter::create(const Params& p) {
  return std::make_unique<BoundingBoxFilter>(
      Eigen::Vector3d(p.get_double("xMin"), p.get_double("yMin"), p.get_double("zMin")),
      Eigen::Vector3d(p.get_double("xMax"), p.get_double("yMax"), p.get_double("zMax")), p.get_bool("removeInside"));
}

ModuleSpec RemoveNaNFilter::spec() {
  return {"RemoveNaNDataPointsFilter", "Removes points with a NaN or infinite coordinate or a NaN normal", {}};
}

std::unique_ptr<DataFilter> RemoveNaNFilter::create(const Params&) { return std::make_unique<RemoveNaNFilter>(); }

ModuleSpec IdentityFilter::spec() { return {"IdentityDataPointsFilter", "Does nothing", {}}; }

std::unique_ptr<DataFilter> IdentityFilter::create(const Params&) { return std::make_unique<IdentityFilter>(); }

}  // namespace robicp
