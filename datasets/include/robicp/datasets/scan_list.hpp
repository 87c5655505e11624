#pragma once
// Scans with ground-truth poses from a trajectory file (TUM, KITTI or CSV) and clouds in any format
// robicp::read_cloud reads: named on each line of a CSV pose file, or the sorted files of a folder.
#include <string>
#include <vector>

#include "robicp/datasets/dataset.hpp"
#include "robicp/datasets/pose_files.hpp"

namespace robicp::study {

struct ScanListOptions {
  std::string name;  // empty: the pose file's stem
  Environment environment = Environment::Unknown;
  PoseFormat format = PoseFormat::Auto;
  // Folder of clouds, used when the pose file names none: its files with a cloud extension (.ply .pcd .vtk
  // .csv .bin .xyz .txt), sorted by name, one per pose. Empty: the pose file's folder.
  std::string cloud_dir;
};

class ScanListDataset : public Dataset {
 public:
  // Reads the poses and resolves the cloud files now (relative names against the pose file's folder), clouds
  // on demand. Throws FileError on a malformed pose file, a missing cloud, or a cloud count != pose count.
  explicit ScanListDataset(const std::string& pose_file, ScanListOptions options = {});

  std::string name() const override { return name_; }
  Environment environment() const override { return environment_; }
  int size() const override { return static_cast<int>(files_.size()); }
  PointCloud scan(int i) const override;
  Eigen::Isometry3d pose(int i) const override;
  const std::string& file(int i) const;

 private:
  void check(int i) const;
  std::string name_;
  Environment environment_;
  std::vector<std::string> files_;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace robicp::study
