#pragma once
// KISS-ICP's odometry (KissICP::RegisterFrame with KISS-ICP's default configuration) fed robicp's scans:
// each scan's pose in the sequence's frame and the time its registration took.
#include <Eigen/Geometry>
#include <kiss_icp/pipeline/KissICP.hpp>

#include "robicp/cloud.hpp"

namespace robicp::peers {

struct KissOptions {
  double max_range = 0;  // m; 0: the first scan's farthest point, at most KISS-ICP's default 100 m
  double min_range = 0;  // m; KISS-ICP's default
  int threads = 1;       // KISS-ICP's max_num_threads (0: every core)
  bool deskew = false;   // per-point times from the azimuth, as KISS-ICP's spinning-lidar loaders make them
};

// KISS-ICP's defaults, with the voxel size its config parser derives from max_range.
kiss_icp::pipeline::KISSConfig kiss_config(const KissOptions& o, const PointCloud& first_scan);

struct KissScan {
  Eigen::Isometry3d pose;  // scanner -> the sequence's world
  double seconds = 0;      // conversion of the scan and RegisterFrame
  std::size_t points = 0, keypoints = 0;  // after the range limits; the voxelized ones ICP aligned
};

class KissOdometry {
 public:
  // `first_pose`: the sequence's pose of the first scan, where KISS-ICP's identity start is put.
  KissOdometry(const kiss_icp::pipeline::KISSConfig& config, bool deskew, const Eigen::Isometry3d& first_pose);
  KissScan add(const PointCloud& scan);

 private:
  kiss_icp::pipeline::KissICP icp_;
  bool deskew_;
  Eigen::Isometry3d origin_;
};

}  // namespace robicp::peers
