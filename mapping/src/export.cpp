#include "robicp/mapping/export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "robicp/datasets/pose_files.hpp"
#include "robicp/error.hpp"
#include "robicp/io/kitti_bin.hpp"
#include "robicp/support/progress.hpp"

namespace robicp::mapping {

namespace {
// KITTI odometry's calib.txt layout (P0-P3 projections, Tr velodyne -> camera), all identity here.
void write_identity_calibration(const std::string& path) {
  std::ofstream f(path);
  for (const char* key : {"P0", "P1", "P2", "P3", "Tr"}) f << key << ": 1 0 0 0 0 1 0 0 0 0 1 0\n";
  if (!f.flush()) throw FileError(path, "", "cannot write the calibration");
}

std::string scan_name(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.bin", i);
  return name;
}
}  // namespace

int write_kitti_folder(const study::Dataset& sequence, const std::string& folder, int scans, bool progress) {
  const int n = scans > 0 ? std::min(scans, sequence.size()) : sequence.size();
  if (n < 1) throw Error(sequence.name() + ": no scan to export");
  const std::filesystem::path dir(folder);
  std::filesystem::create_directories(dir / "velodyne");
  const Eigen::Isometry3d first_inverse = sequence.pose(0).inverse();
  std::vector<Eigen::Isometry3d> poses;
  Progress bar("export", n);
  for (int i = 0; i < n; ++i) {
    write_kitti_bin((dir / "velodyne" / scan_name(i)).string(), sequence.scan(i));
    poses.push_back(first_inverse * sequence.pose(i));
    if (progress) bar.add(1);
  }
  if (progress) bar.finish();
  study::write_kitti_poses((dir / "poses.txt").string(), poses);
  write_identity_calibration((dir / "calib.txt").string());
  return n;
}

}  // namespace robicp::mapping
