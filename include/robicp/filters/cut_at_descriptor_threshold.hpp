#pragma once
// CutAtDescriptorThresholdDataPointsFilter: removes the points whose descriptor `descName` (its first row) is
// above the threshold (useLargerThan) or below it; a value equal to the threshold is kept, a NaN removed.
#include <string>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

class CutAtDescriptorThresholdFilter : public DataFilter {
 public:
  CutAtDescriptorThresholdFilter(std::string descriptor, bool cut_larger = true, double threshold = 0)
      : descriptor_(std::move(descriptor)), cut_larger_(cut_larger), threshold_(threshold) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "CutAtDescriptorThresholdDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  std::string descriptor_;
  bool cut_larger_;
  double threshold_;
};

}  // namespace robicp
