#pragma once
// The ETH "Challenging Datasets for Point Cloud Registration" (Pomerleau et al. 2012, IJRR), as published:
//   <root>/local_frame/Hokuyo_<id>.csv      scan in the scanner frame
//   <root>/global_frame/PointCloud<id>.csv  same scan in the global frame
//   <root>/global_frame/pose_scanner_leica.csv   header, then per scan: poseId, timestamp, T00 .. T33
//   <root>/global_frame/overlap_<sequence>.csv   N x N overlap ratios, each row ending with ','
//     (taken as row = reference, column = reading, like compute_overlap_matrix; the files do not say)
// Scan CSVs have the header Time_in_sec,x,y,z,Intensities,2DscanId,PointId; columns are found by name
// (robicp::read_csv), the other columns becoming descriptors. The archives' csv_local/csv_global folder
// names are accepted too.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "robicp/datasets/dataset.hpp"
#include "robicp/datasets/overlap.hpp"

namespace robicp::study {

// hauptgebaude -> Structured, gazebo_summer/gazebo_winter -> SemiStructured, wood_summer/wood_autumn ->
// Unstructured, anything else Unknown (case-insensitive).
Environment eth_environment(const std::string& sequence);

struct EthPose {
  int id = 0;  // the <id> of Hokuyo_<id>.csv
  double timestamp = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // scanner -> global
};
// Throws FileError naming the file, line and what was expected (18 values, a rigid 4x4 matrix).
std::vector<EthPose> read_eth_poses(const std::string& path);
// Rows of equal length, a trailing ',' allowed; values in [0, 1]. `n` > 0 requires an n x n matrix.
Eigen::MatrixXd read_eth_overlap(const std::string& path, int n = 0);

class EthDataset : public Dataset, public OverlapSource {
 public:
  // `sequence` names the overlap file and the environment; empty: the root folder's name. Reads the
  // poses and the overlap matrix now, scans on demand. Throws FileError on a missing or malformed file.
  explicit EthDataset(const std::string& root, std::string sequence = "");

  std::string name() const override { return sequence_; }
  Environment environment() const override { return eth_environment(sequence_); }
  int size() const override { return static_cast<int>(poses_.size()); }
  PointCloud scan(int i) const override;  // local_frame/Hokuyo_<id>.csv
  Eigen::Isometry3d pose(int i) const override;
  const Eigen::MatrixXd& overlap_matrix() const override { return overlap_; }

  PointCloud global_scan(int i) const;  // global_frame/PointCloud<id>.csv
  double timestamp(int i) const;

 private:
  const EthPose& at(int i) const;
  std::string local_dir_, global_dir_, sequence_;
  std::vector<EthPose> poses_;
  Eigen::MatrixXd overlap_;
};

// Writes a dataset in exactly the published layout under `dir` (created), for tests and examples:
// scans in the scanner frame; descriptors Time_in_sec, Intensities, 2DscanId, PointId are written when present
// (else 0, -1, 0 and the point index). poses[i] gets poseId i. Throws FileError on a failed write.
void write_eth_fixture(const std::string& dir, const std::string& sequence, const std::vector<PointCloud>& scans,
                       const std::vector<Eigen::Isometry3d>& poses, const Eigen::MatrixXd& overlap);

}  // namespace robicp::study
