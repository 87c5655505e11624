#pragma once
// A registration pair with exact ground truth made from one real scan: two crops sharing a band whose width
// sets the overlap, each independently sampled and given range noise, the reading moved by a known transform.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "robicp/datasets/dataset.hpp"
#include "robicp/datasets/overlap.hpp"

namespace robicp::study {

struct DerivedPairOptions {
  double overlap = 0.7;  // target, as overlap() measures it (reading against reference, world frame)
  // The scan is split across this direction: reference = low side, reading = high side, plus the shared band.
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double keep_ratio = 0.75;  // each crop keeps each of its points with this probability, independently
  double range_noise = 0.0;  // std (m) of Gaussian noise along the ray from sensor_origin
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();
  double max_translation = 1.0, max_angle_deg = 10.0;  // of the random truth (reading -> reference)
  // Measures the achieved overlap; the spacing term lets sparse far-range points of a sampled scan overlap.
  OverlapOptions measure{0.1, 3.0, 4};
  std::uint64_t seed = 0;
};

struct DerivedPair {
  PointCloud reference;  // in the scan's frame (= world)
  PointCloud reading;    // in its own frame: truth * reading = its points in the scan's frame
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();  // reading -> reference
  double overlap = 0;                                       // achieved, measured with options.measure
  std::vector<Index> reference_ids, reading_ids;            // source scan column of each point
};

// Deterministic from options.seed. The band is searched so the measured overlap is as close to the target
// as the scan allows. Throws robicp::Error on an empty scan or options out of range.
DerivedPair derive_pair(const PointCloud& scan, const DerivedPairOptions& options = {});

// The pair as a 2-scan Dataset: scan 0 = reference (pose identity), scan 1 = reading (pose = truth).
class DerivedPairDataset : public Dataset, public OverlapSource {
 public:
  DerivedPairDataset(std::string name, DerivedPair pair, Environment environment = Environment::Unknown);

  std::string name() const override { return name_; }
  Environment environment() const override { return environment_; }
  int size() const override { return 2; }
  PointCloud scan(int i) const override;
  Eigen::Isometry3d pose(int i) const override;
  // M(0, 1) = pair.overlap; M(1, 0) = 0 (not measured), so select_pairs keeps scan 0 as the reference.
  const Eigen::MatrixXd& overlap_matrix() const override { return overlap_; }
  const DerivedPair& pair() const { return pair_; }

 private:
  std::string name_;
  DerivedPair pair_;
  Environment environment_;
  Eigen::MatrixXd overlap_;
};

}  // namespace robicp::study
