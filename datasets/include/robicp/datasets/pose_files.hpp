#pragma once
// Trajectory files giving one scanner -> world pose per scan.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace robicp::study {

enum class PoseFormat {
  Auto,   // .csv -> Csv; otherwise 8 fields a line -> Tum, 12 -> Kitti
  Tum,    // timestamp tx ty tz qx qy qz qw (blank separated, '#' comments)
  Kitti,  // 12 values: the 3x4 matrix [R | t], row-major
  Csv,    // file,tx,ty,tz,qx,qy,qz,qw or tx,ty,tz,qx,qy,qz,qw; an optional header line
};

struct PoseEntry {
  std::string file;      // the cloud named on the line (Csv only), as written
  double timestamp = 0;  // Tum only
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// Each throws FileError naming the file, line and what was expected (count of values, a non-zero
// quaternion, an orthonormal rotation). Quaternions are normalized.
std::vector<PoseEntry> read_tum_poses(const std::string& path);
std::vector<PoseEntry> read_kitti_poses(const std::string& path);
std::vector<PoseEntry> read_csv_poses(const std::string& path);
std::vector<PoseEntry> read_poses(const std::string& path, PoseFormat format = PoseFormat::Auto);

// TUM trajectory (timestamp tx ty tz qx qy qz qw, 17 significant digits: reads back to the same doubles up to
// the quaternion's rounding). Throws FileError if the file cannot be written.
void write_tum_poses(const std::string& path, const std::vector<PoseEntry>& poses);
// KITTI poses (the 3x4 matrix [R | t] row-major a line, 17 significant digits). Throws FileError likewise.
void write_kitti_poses(const std::string& path, const std::vector<Eigen::Isometry3d>& poses);

}  // namespace robicp::study
