#pragma once
// Motion compensation of a rotating lidar's sweep: each point was measured at its own time while the scanner
// moved; under constant velocity, each point is moved to where the scanner was at the middle of the sweep.
#include <Eigen/Geometry>
#include <string>

#include "robicp/cloud.hpp"

namespace robicp::mapping {

// The per-point time descriptors a scan may carry, in the order they are looked for.
const char* const* time_descriptors();
// The scan's time descriptor's name, or "" if it has none.
std::string time_descriptor(const PointCloud& scan);

// `motion`: the scanner's motion over one sweep (pose at its start -> pose at its end, the previous scan to
// this one under constant velocity). Times are normalised to [0, 1] by the sweep's first and last; a point at
// s is moved by exp((s - 1/2) log(motion)). Throws robicp::Error if the descriptor is missing or not 1 row.
// A sweep whose times are all equal is left as it is.
void deskew(PointCloud& scan, const std::string& time_field, const Eigen::Isometry3d& motion);

// SE(3) exponential and logarithm, (rotation vector, translation) <-> rigid transform (Barfoot, State
// Estimation for Robotics, 2017, Sec. 7.1.9).
Eigen::Isometry3d se3_exp(const Eigen::Matrix<double, 6, 1>& xi);
Eigen::Matrix<double, 6, 1> se3_log(const Eigen::Isometry3d& T);

}  // namespace robicp::mapping
