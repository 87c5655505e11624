#include "robicp/filters/angle_limit.hpp"

#include <cmath>
#include <limits>
#include <memory>

#include "keep_if.hpp"

namespace robicp {

namespace {
constexpr double kDegPerRad = 57.295779513082320876798;
}

void AngleLimitFilter::apply(PointCloud& cloud, Rng&) const {
  keep_if(cloud, [&](Index i) {
    const Eigen::Vector3d p = cloud.points.col(i).cast<double>();
    const double planar = std::hypot(p.x(), p.y());
    // atan2 rather than libpointmatcher's acos(z / r) and acos(x / r_xy): the same angles, and a point on the
    // z axis (or at the origin) gets phi = 0 (and theta = 0) instead of NaN.
    const double theta = std::atan2(planar, p.z()) * kDegPerRad;
    double phi = std::atan2(std::abs(p.y()), p.x()) * kDegPerRad;
    if (p.y() < 0) phi = -phi;
    // The wedge is closed; libpointmatcher removes boundary points with either removeInside.
    const bool inside = phi >= w_.phi_min && phi <= w_.phi_max && theta >= w_.theta_min && theta <= w_.theta_max;
    return inside != remove_inside_;
  });
}

ModuleSpec AngleLimitFilter::spec() {
  const double inf = std::numeric_limits<double>::infinity();
  return {"AngleLimitDataPointsFilter",
          "Subsampling: removes points inside (or outside) a spherical wedge of azimuth phi and polar angle theta",
          {double_param("phiMin", -inf, "lowest azimuth of the wedge (degrees, from +x towards +y, in [-180, 180])"),
           double_param("phiMax", -inf, "highest azimuth of the wedge (degrees)"),
           double_param("thetaMin", -inf, "lowest polar angle of the wedge (degrees from +z, in [0, 180])"),
           double_param("thetaMax", -inf, "highest polar angle of the wedge (degrees)"),
           bool_param("removeInside", true, "1: remove the points inside the wedge; 0: remove those outside")}};
}

std::unique_ptr<DataFilter> AngleLimitFilter::create(const Params& p) {
  return std::make_unique<AngleLimitFilter>(
      AngleWedge{p.get_double("phiMin"), p.get_double("phiMax"), p.get_double("thetaMin"), p.get_double("thetaMax")},
      p.get_bool("removeInside"));
}

}  // namespace robicp
