#pragma once
// How far a mapped trajectory is from a reference: the end-point error and the relative pose error per
// segment of travelled distance (translation %, rotation deg/m), as the KITTI odometry benchmark reports.
#include <Eigen/Geometry>
#include <vector>

namespace robicp::mapping {

struct TrajectoryError {
  double length = 0;               // distance travelled along the reference (m)
  double end_translation = 0;      // |t| of the last poses' difference (m), first poses aligned
  double end_rotation_deg = 0;
  double segment = 10;             // segment length of the relative errors (m)
  int segments = 0;                // how many segments were evaluated (one per start pose)
  double rpe_translation_percent = 0, rpe_rotation_deg_per_m = 0;  // means over the segments
};

// Poses scanner -> world, one per scan, the same scans in both. The estimate is first moved so that its first
// pose equals the reference's. Throws robicp::Error if the counts differ or are below 2.
TrajectoryError evaluate(const std::vector<Eigen::Isometry3d>& estimate, const std::vector<Eigen::Isometry3d>& reference,
                         double segment = 10);

}  // namespace robicp::mapping
