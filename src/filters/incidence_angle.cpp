#include "robicp/filters/incidence_angle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "util/descriptors.hpp"

namespace robicp {

void IncidenceAngleFilter::apply(PointCloud& cloud, Rng&) const {
  const Matrix3Xf& normals = require_normals(cloud, name());
  const Eigen::MatrixXf& dirs = require_descriptor(cloud, "observationDirections", name(), 3);
  Eigen::MatrixXf angles(1, cloud.size());
  for (Index i = 0; i < cloud.size(); ++i) {
    const double len = dirs.col(i).cast<double>().norm();
    const double cos = normals.col(i).cast<double>().dot(dirs.col(i).cast<double>()) / len;
    // Clamped so that rounding past +-1 is no NaN; a point at the sensor (len 0) has no angle: NaN, where
    // libpointmatcher's normalized() of a zero vector gives pi / 2.
    angles(0, i) =
        len > 0 ? static_cast<float>(std::acos(std::clamp(cos, -1.0, 1.0))) : std::numeric_limits<float>::quiet_NaN();
  }
  cloud.set_descriptor("incidenceAngles", std::move(angles));
}

ModuleSpec IncidenceAngleFilter::spec() {
  return {"IncidenceAngleDataPointsFilter",
          "Adds 'incidenceAngles': the angle between normal and observation direction; needs normals and "
          "observationDirections",
          {}};
}

std::unique_ptr<DataFilter> IncidenceAngleFilter::create(const Params&) {
  return std::make_unique<IncidenceAngleFilter>();
}

}  // namespace robicp
