#include "robicp/datasets/kitti_sequence.hpp"

#include <algorithm>
#include <filesystem>

#include "number_lines.hpp"
#include "rigid.hpp"
#include "robicp/datasets/pose_files.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"

namespace robicp::study {

namespace fs = std::filesystem;

namespace {
// calib.txt's "Tr:" line (12 values, row-major [R | t]) as velodyne -> camera.
Eigen::Isometry3d read_velodyne_to_camera(const std::string& path) {
  detail::LineReader in(path);
  for (std::string_view line; in.next(line);) {
    if (line.substr(0, 3) != "Tr:") continue;
    auto fields = detail::split_fields(line.substr(3));
    const std::vector<double> v = detail::parse_numbers(in, fields, 12, "12 values after 'Tr:'");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) T.matrix()(r, c) = v[static_cast<size_t>(4 * r + c)];
    if (!detail::is_rotation(T.linear())) in.fail("'Tr:' is not a rigid transform");
    return T;
  }
  throw FileError(path, "", "no 'Tr:' line (velodyne -> camera calibration)");
}
}  // namespace

KittiSequence::KittiSequence(const std::string& folder) : name_(fs::path(folder).filename().string()) {
  const fs::path dir(folder), velodyne = dir / "velodyne";
  if (!fs::is_directory(velodyne)) throw FileError(velodyne.string(), "", "missing folder of scans (*.bin)");
  for (const auto& e : fs::directory_iterator(velodyne))
    if (e.is_regular_file() && e.path().extension() == ".bin") scans_.push_back(e.path().string());
  std::sort(scans_.begin(), scans_.end());
  const Eigen::Isometry3d tr = read_velodyne_to_camera((dir / "calib.txt").string());
  const std::string pose_file = (dir / "poses.txt").string();
  for (const PoseEntry& p : read_kitti_poses(pose_file)) poses_.push_back(p.pose * tr);
  if (poses_.size() != scans_.size())
    throw FileError(pose_file, "", "has " + std::to_string(poses_.size()) + " poses but velodyne/ has " +
                                       std::to_string(scans_.size()) + " scans");
}

PointCloud KittiSequence::scan(int i) const {
  if (i < 0 || i >= size()) throw Error(name_ + ": scan " + std::to_string(i) + " out of range");
  return read_cloud(scans_[static_cast<size_t>(i)]);
}

Eigen::Isometry3d KittiSequence::pose(int i) const {
  if (i < 0 || i >= size()) throw Error(name_ + ": scan " + std::to_string(i) + " out of range");
  return poses_[static_cast<size_t>(i)];
}

}  // namespace robicp::study
