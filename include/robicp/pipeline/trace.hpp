#pragma once
// A recorder of the ICP loop: every iteration's estimate, pairs and weights, kept for viewers after the call.
#include <Eigen/Geometry>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/pipeline/observer.hpp"

namespace robicp {

// One iteration, copied from its IterationView.
struct IterationRecord {
  int iteration = 0;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // reading -> reference, after the iteration
  double scale = 1;
  std::vector<int> reading_ids, reference_ids;  // per pair: its point in the filtered reading, in the reference
  Eigen::ArrayXf weights;                       // per pair: w(e_m)
};

// Give observer() to Icp::align or Icp::register_reading; afterwards iterations() holds every iteration and
// reading() the filtered reading they index. Not thread-safe: one trace per registration.
class RegistrationTrace {
 public:
  IterationObserver observer();
  const std::vector<IterationRecord>& iterations() const { return iterations_; }
  const PointCloud& reading() const { return reading_; }
  // Per point of reading(): the mean weight of its pairs in `iteration`, or -1 where it has none.
  Eigen::ArrayXf point_weights(size_t iteration) const;

 private:
  void record(const IterationView& view);
  std::vector<IterationRecord> iterations_;
  PointCloud reading_;
};

}  // namespace robicp
