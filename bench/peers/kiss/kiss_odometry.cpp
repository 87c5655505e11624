#include "kiss_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace robicp::peers {

namespace {
constexpr double kKissDefaultMaxRange = 100;  // KISS-ICP's DataConfig.max_range

double farthest_point(const PointCloud& scan) {
  double r = 0;
  for (Index i = 0; i < scan.size(); ++i) r = std::max(r, static_cast<double>(scan.points.col(i).norm()));
  return r;
}

std::vector<Eigen::Vector3d> to_kiss(const PointCloud& scan) {
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(scan.size()));
  for (Index i = 0; i < scan.size(); ++i) out[static_cast<std::size_t>(i)] = scan.points.col(i).cast<double>();
  return out;
}

// KISS-ICP's kitti_raw.py / boreas.py: t = 0.5 (yaw / pi + 1) with yaw = -atan2(y, x), in [0, 1].
std::vector<double> azimuth_times(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> t(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) t[i] = 0.5 * (-std::atan2(points[i].y(), points[i].x()) / M_PI + 1.0);
  return t;
}
}  // namespace

kiss_icp::pipeline::KISSConfig kiss_config(const KissOptions& o, const PointCloud& first_scan) {
  kiss_icp::pipeline::KISSConfig c;
  c.max_range = o.max_range > 0 ? o.max_range : std::min(kKissDefaultMaxRange, std::ceil(farthest_point(first_scan)));
  c.min_range = o.min_range;
  c.voxel_size = c.max_range / 100.0;  // KISS-ICP's config parser: voxel_size = max_range / 100
  c.max_num_threads = o.threads;
  c.deskew = o.deskew;
  return c;
}

KissOdometry::KissOdometry(const kiss_icp::pipeline::KISSConfig& config, bool deskew, const Eigen::Isometry3d& first_pose)
    : icp_(config), deskew_(deskew), origin_(first_pose) {}

KissScan KissOdometry::add(const PointCloud& scan) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Eigen::Vector3d> points = to_kiss(scan);
  const auto [frame, keypoints] = icp_.RegisterFrame(points, deskew_ ? azimuth_times(points) : std::vector<double>{});
  KissScan s;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.pose = origin_ * Eigen::Isometry3d(icp_.pose().matrix());
  s.points = frame.size();
  s.keypoints = keypoints.size();
  return s;
}

}  // namespace robicp::peers
