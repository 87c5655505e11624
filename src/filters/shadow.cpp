#include "robicp/filters/shadow.hpp"

#include <cmath>
#include <memory>

#include "keep_if.hpp"
#include "util/descriptors.hpp"

namespace robicp {

ShadowFilter::ShadowFilter(double eps) : sin_eps_(std::sin(eps)) {}

// libpointmatcher keeps |n/|n| . p/|p|| > sin(eps), written without the divisions: a zero or NaN normal and a
// point at the origin fail it, as they do there.
void ShadowFilter::apply(PointCloud& cloud, Rng&) const {
  const Matrix3Xf& normals = require_normals(cloud, "ShadowDataPointsFilter");
  keep_if(cloud, [&](Index i) {
    const Eigen::Vector3d n = normals.col(i).cast<double>(), p = cloud.points.col(i).cast<double>();
    return std::abs(n.dot(p)) > sin_eps_ * n.norm() * p.norm();
  });
}

ModuleSpec ShadowFilter::spec() {
  return {"ShadowDataPointsFilter",
          "Removes points whose normal is within eps of perpendicular to the line of sight (needs normals)",
          {double_param("eps", 0.1, "angle to the perpendicular under which a point is removed (rad)", 0.0, 3.1416)}};
}

std::unique_ptr<DataFilter> ShadowFilter::create(const Params& p) {
  return std::make_unique<ShadowFilter>(p.get_double("eps"));
}

}  // namespace robicp
