#pragma once
// How far a mapped trajectory is from a reference: the end-point error and the relative pose error per
// segment of travelled distance (translation %, rotation deg/m), and the KITTI odometry benchmark's metric.
#include <Eigen/Geometry>
#include <vector>

namespace robicp::mapping {

// The KITTI odometry devkit's metric: segments of 100, 200, ..., 800 m starting every `step`-th pose.
struct KittiError {
  int segments = 0;                 // (first pose, length) pairs whose length the reference travels
  double translation_percent = 0;   // mean of |t| / length of each segment's error, in %
  double rotation_deg_per_m = 0;    // mean of angle / length
};

struct TrajectoryError {
  double length = 0;               // distance travelled along the reference (m)
  double end_translation = 0;      // |t| of the last poses' difference (m), first poses aligned
  double end_rotation_deg = 0;
  double segment = 10;             // segment length of the relative errors (m)
  int segments = 0;                // how many segments were evaluated (one per start pose)
  double rpe_translation_percent = 0, rpe_rotation_deg_per_m = 0;  // means over the segments
  KittiError kitti;                // evaluate_kitti() of the same poses
};

// Poses scanner -> world, one per scan, the same scans in both. The estimate is first moved so that its first
// pose equals the reference's. Throws robicp::Error if the counts differ or are below 2.
TrajectoryError evaluate(const std::vector<Eigen::Isometry3d>& estimate, const std::vector<Eigen::Isometry3d>& reference,
                         double segment = 10);

// The devkit's metric alone; it compares relative motions, so no alignment is needed. Throws like evaluate().
KittiError evaluate_kitti(const std::vector<Eigen::Isometry3d>& estimate, const std::vector<Eigen::Isometry3d>& reference,
                          int step = 10);

}  // namespace robicp::mapping
