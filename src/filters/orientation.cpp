#include "robicp/filters/orientation.hpp"

#include <memory>

#include "util/descriptors.hpp"

namespace robicp {

void ObservationDirectionFilter::apply(PointCloud& cloud, Rng&) const {
  cloud.set_descriptor("observationDirections", (-cloud.points).colwise() + sensor_);
}

void OrientNormalsFilter::apply(PointCloud& cloud, Rng&) const {
  require_normals(cloud, "OrientNormalsDataPointsFilter");
  const Eigen::MatrixXf& dirs = require_descriptor(cloud, "observationDirections", "OrientNormalsDataPointsFilter", 3);
  for (Index i = 0; i < cloud.size(); ++i) {
    const float dot = cloud.normals.col(i).dot(dirs.col(i));
    if (toward_center_ ? dot < 0 : dot > 0) cloud.normals.col(i) *= -1.f;
  }
}

ModuleSpec ObservationDirectionFilter::spec() {
  return {"ObservationDirectionDataPointsFilter",
          "Adds 'observationDirections': the vector from each point to the sensor at (x, y, z)",
          {double_param("x", 0, "sensor x"), double_param("y", 0, "sensor y"), double_param("z", 0, "sensor z")}};
}

std::unique_ptr<DataFilter> ObservationDirectionFilter::create(const Params& p) {
  return std::make_unique<ObservationDirectionFilter>(
      Eigen::Vector3d(p.get_double("x"), p.get_double("y"), p.get_double("z")).cast<float>());
}

ModuleSpec OrientNormalsFilter::spec() {
  return {"OrientNormalsDataPointsFilter",
          "Flips normals towards (or away from) the sensor; needs normals and observationDirections",
          {bool_param("towardCenter", true, "normals face the sensor (1) or away from it (0)")}};
}

std::unique_ptr<DataFilter> OrientNormalsFilter::create(const Params& p) {
  return std::make_unique<OrientNormalsFilter>(p.get_bool("towardCenter"));
}

}  // namespace robicp
