#pragma once
// The covariance of an ICP step from range noise on the matched points (Censi 2007):
//   cov(x) = (d2J/dx2)^-1 (d2J/dz dx) cov(z) (d2J/dz dx)^T (d2J/dx2)^-1,
// z = the range of each pair's reading and reference point along its line of sight from the frame's origin,
// independent with standard deviation sigma; J = sum w e^2 at the step's solution, Gauss-Newton Hessian.
#include <optional>

#include "observable_solve.hpp"
#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

// The spec of a *WithCov minimizer: its base's, renamed, with sensorStdDev (libpointmatcher: 0.01, [0, inf)).
ModuleSpec with_covariance(ModuleSpec base, const std::string& name);

// Point-to-plane residual e = n . (step p - q). x = (rx, ry, rz, tx, ty, tz) of the left perturbation
// exp(x) * step; only the `free` DoFs vary (the others have zero variance). `planar`: normals' z taken as 0
// (force2D). Empty if the Hessian is singular over the free DoFs (no positive weight, an unobservable direction).
std::optional<Matrix6d> point_to_plane_covariance(const MatchedPairs& pairs, const Eigen::Isometry3d& step, bool planar,
                                                  FreeDofs free, double sigma);

// Point-to-point residual e = step p - q, its three coordinates as three residuals; same x and conventions.
std::optional<Matrix6d> point_to_point_covariance(const MatchedPairs& pairs, const Eigen::Isometry3d& step,
                                                  double sigma);

}  // namespace robicp
