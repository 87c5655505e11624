#include "robicp/datasets/derived_pair.hpp"
#include "robicp/error.hpp"

namespace robicp::study {

DerivedPairDataset::DerivedPairDataset(std::string name, DerivedPair pair, Environment environment)
    : name_(std::move(name)), pair_(std::move(pair)), environment_(environment) {
  overlap_ = Eigen::MatrixXd::Identity(2, 2);
  overlap_(0, 1) = pair_.overlap;
  overlap_(1, 0) = 0;
}

PointCloud DerivedPairDataset::scan(int i) const {
  if (i != 0 && i != 1)
    throw Error("DerivedPairDataset " + name_ + ": scan " + std::to_string(i) + " out of range [0, 2)");
  return i == 0 ? pair_.reference : pair_.reading;
}

Eigen::Isometry3d DerivedPairDataset::pose(int i) const {
  if (i != 0 && i != 1)
    throw Error("DerivedPairDataset " + name_ + ": scan " + std::to_string(i) + " out of range [0, 2)");
  return i == 0 ? Eigen::Isometry3d::Identity() : pair_.truth;
}

}  // namespace robicp::study
