#pragma once
// A KITTI odometry sequence folder: velodyne/*.bin (float32 x y z intensity), poses.txt (left camera poses,
// 3x4 row-major per line) and calib.txt (its "Tr:" line: velodyne -> camera). The scanner's pose is
// P_i * Tr: velodyne -> world, world being the first camera frame.
#include <string>
#include <vector>

#include "robicp/datasets/dataset.hpp"

namespace robicp::study {

class KittiSequence : public Dataset {
 public:
  // Throws FileError naming the file (and line) if the folder, a file or the Tr line is missing or malformed,
  // or if poses and scans differ in count.
  explicit KittiSequence(const std::string& folder);

  std::string name() const override { return name_; }
  Environment environment() const override { return Environment::Unknown; }
  int size() const override { return static_cast<int>(scans_.size()); }
  PointCloud scan(int i) const override;
  Eigen::Isometry3d pose(int i) const override;

 private:
  std::string name_;
  std::vector<std::string> scans_;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace robicp::study
