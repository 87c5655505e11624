#pragma once
// Solving normal equations only in their observable subspace (solution remapping, Zhang et al. 2016).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "point_to_plane_system.hpp"

namespace robicp {

struct ObservableSolution {
  // (omega, t'): p -> centre + exp([omega]x) (p - centre) + t' to first order; zero along unobservable directions
  Vector6d x = Vector6d::Zero();
  bool degenerate = false;
  std::string degeneracy;  // e.g. "translation along (0.00, 1.00, 0.00) unobservable (eigenvalue ratio ...)"
  double min_ratio = 0;    // smallest / largest eigenvalue of the centred, scaled system (over the free DoFs)
  std::vector<Eigen::Vector3d> lost_translations;  // unit directions along which t is not updated
  std::vector<Eigen::Vector3d> lost_rotations;     // unit axes about which R is not updated ...
  Eigen::Vector3d rotation_centre = Eigen::Vector3d::Zero();  // ... through this point (nearest to all axes)
};

// The degrees of freedom solved for (the others are kept): all six, or libpointmatcher's force2D / force4DOF.
enum class FreeDofs { All, XYYaw, XYZYaw };

// Solves A x = b over the `free` DoFs (x = (omega x, y, z, t x, y, z)), where x = (omega, t) means
// p -> p + omega x p + t. The eigen-analysis uses rotations about `centre` scaled by `length` (metres), so
// that rad and m are comparable; eigen-directions with lambda < threshold * lambda_max are dropped. The
// answer is returned in those centred coordinates (rotation about `centre`).
ObservableSolution solve_observable(const Matrix6d& A, const Vector6d& b, const Eigen::Vector3d& centre,
                                    double length, FreeDofs free, double threshold);

// "translation along (0.00, 1.00, 0.00)", "translation along any direction normal to (...)",
// "rotation (every direction)", ... for 1, 2 or 3 unit directions.
std::string describe_lost(const std::vector<Eigen::Vector3d>& dirs, const char* what, const char* prep);

}  // namespace robicp
