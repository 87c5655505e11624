#pragma once
// A source of scans with ground-truth poses: the ETH datasets, the built-in simulator, a scan list,
// or pairs derived from one real scan.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"

namespace robicp::study {

// The paper's three environment types.
enum class Environment { Structured, SemiStructured, Unstructured, Unknown };
const char* to_string(Environment e);

class Dataset {
 public:
  virtual ~Dataset() = default;
  virtual std::string name() const = 0;          // e.g. "hauptgebaude", "sim-structured"
  virtual Environment environment() const = 0;
  virtual int size() const = 0;                  // number of scans
  virtual PointCloud scan(int i) const = 0;      // in the scanner frame
  virtual Eigen::Isometry3d pose(int i) const = 0;  // scanner -> world (ground truth)
};

// Two scans of a dataset with their ground truth and overlap.
struct ScanPair {
  int reference = 0, reading = 0;
  double overlap = 0;                 // in [0, 1], as the ETH datasets define it
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();  // reading -> reference
};

}  // namespace robicp::study
