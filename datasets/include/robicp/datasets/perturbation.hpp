#pragma once
// The paper's initial perturbations and error metrics (Experiments section).
#include <Eigen/Geometry>
#include <cstdint>

namespace robicp {

// Translation uniform in a ball of radius `max_translation`; rotation angle uniform in [0, max_angle_deg]
// about a uniformly random axis.
Eigen::Isometry3d random_perturbation(std::uint64_t seed, double max_translation = 1.0, double max_angle_deg = 25.0);

// With Delta = A^-1 B: |Delta_T| and theta = arccos((tr(Delta_R) - 1) / 2) (radians).
double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace robicp
