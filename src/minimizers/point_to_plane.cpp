// PointToPlaneErrorMinimizer: one Gauss-Newton step of sum w (n . (R p + t - q))^2 (Chen & Medioni 1992).
#include "robicp/minimizers/point_to_plane.hpp"

#include "observable_solve.hpp"
#include "robicp/error.hpp"

namespace robicp {

PointToPlaneErrorMinimizer::PointToPlaneErrorMinimizer(bool force2D, bool force4DOF, double degeneracy_threshold)
    : force2D_(force2D), force4DOF_(force4DOF), threshold_(degeneracy_threshold) {
  if (force2D && force4DOF) throw ConfigError(name() + ": force2D and force4DOF cannot both be set");
}

ModuleSpec PointToPlaneErrorMinimizer::spec() {
  return {"PointToPlaneErrorMinimizer",
          "Point-to-plane error n.(Rp+t-q), linearised (Chen & Medioni 1992); needs reference normals; "
          "unobservable directions are reported and left unchanged",
          {bool_param("force2D", false, "If 1, solve only x, y and yaw (normals projected on the XY-plane)"),
           bool_param("force4DOF", false, "If 1, solve only x, y, z and yaw; roll and pitch keep the prior"),
           double_param("degeneracyThreshold", 1e-3,
                        "A direction whose eigenvalue of the centred, RMS-radius-scaled 6x6 system is below this "
                        "fraction of the largest is unobservable: reported and not updated",
                        0, 1, false, true)}};
}

std::unique_ptr<ErrorMinimizer> PointToPlaneErrorMinimizer::create(const Params& p) {
  return std::make_unique<PointToPlaneErrorMinimizer>(p.get_bool("force2D"), p.get_bool("force4DOF"),
                                                      p.get_double("degeneracyThreshold"));
}

Eigen::Isometry3d twist_to_delta(const Vector6d& x, const Eigen::Vector3d& centre) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d omega = x.head<3>();
  const double angle = omega.norm();
  if (angle > 0) T.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();  // exp([omega]x)
  T.translation() = centre + x.tail<3>() - T.linear() * centre;
  return T;
}

MinimizerResult PointToPlaneErrorMinimizer::solve(const MatchedPairs& pairs) const {
  if (!pairs.reference_normals)
    throw Error(name() + " needs reference normals, but the reference has none: add a normal-computing filter "
                         "(e.g. SurfaceNormalDataPointsFilter) to referenceDataPointsFilters");
  const PointToPlaneSystem sys = accumulate_point_to_plane(pairs, force2D_);
  MinimizerResult r;
  if (sys.positive == 0 || !(sys.weight_sum > 0)) {
    r.degenerate = true;
    r.degeneracy = "no pair with a positive weight: transformation not updated";
    return r;
  }
  if (!sys.A.allFinite() || !sys.b.allFinite())
    throw Error(name() + ": non-finite point, normal or weight among the matched pairs");
  const FreeDofs free = force2D_ ? FreeDofs::XYYaw : force4DOF_ ? FreeDofs::XYZYaw : FreeDofs::All;
  // Rotation about the reading centroid: unobservable directions stay exactly unchanged, not just to first order.
  const Eigen::Vector3d centre = sys.centroid();
  const ObservableSolution s = solve_observable(sys.A, sys.b, centre, sys.rms_radius(), free, threshold_);
  r.delta = twist_to_delta(s.x, centre);
  r.degenerate = s.degenerate;
  r.degeneracy = s.degeneracy;
  return r;
}

}  // namespace robicp
