#pragma once
// A watcher of the ICP loop: what each iteration matched, weighed and estimated (viewers, the Python API).
#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp {

// One iteration, after its minimization and checks. The pointers are valid during the call only.
struct IterationView {
  int iteration = 0;                                            // 0-based
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // the estimate after it, reading -> reference
  double scale = 1;
  const PointCloud* reading = nullptr;              // the filtered reading, in its own frame
  const std::vector<int>* reading_ids = nullptr;    // per pair (Eq. 3): its point in *reading
  const std::vector<int>* reference_ids = nullptr;  // per pair: its point in Reference::cloud
  const Eigen::ArrayXf* weights = nullptr;          // per pair: w(e_m), the outlier filters' product
};

// Called once per iteration when given to Icp::align; without one the loop does nothing extra.
using IterationObserver = std::function<void(const IterationView&)>;

}  // namespace robicp
