#pragma once
// A traced registration as the renderer and the page draw it.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robicp/pipeline/icp.hpp"
#include "robicp/pipeline/trace.hpp"
#include "robicp/view/render.hpp"

namespace robicp::view {

// One registration of the reading onto the reference: its trace, result and start.
struct TracedRun {
  std::string name;  // e.g. the config file
  RegistrationTrace trace;
  Result result;
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
};

// p -> T (s p) as a 4x4 (the registration's map, RegistrationTrace's records).
Eigen::Matrix4f map_matrix(const Eigen::Isometry3d& transform, double scale);
// The filtered reading at the initial and the final estimate, its final weights (-1 without a pair).
Scene scene_of(const Eigen::Matrix3Xf& reference, const TracedRun& run);
// Every `stride`-th column, stride = ceil(cols / budget) (all of them when they fit).
Eigen::Matrix3Xf decimate(const Eigen::Matrix3Xf& points, Eigen::Index budget);

}  // namespace robicp::view
