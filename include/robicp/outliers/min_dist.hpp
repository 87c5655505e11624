#pragma once
// MinDistOutlierFilter (libpointmatcher's name): hard rejection of the matches closer than minDist > 0 [1],
// w = 1 if d >= minDist, else 0, on point-to-point distances.
#include <memory>

#include "robicp/outliers/outlier_filter.hpp"

namespace robicp {

class MinDistOutlierFilter : public OutlierFilter {
 public:
  explicit MinDistOutlierFilter(double min_dist);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "MinDistOutlierFilter"; }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;

 private:
  float min_dist_;
};

}  // namespace robicp
