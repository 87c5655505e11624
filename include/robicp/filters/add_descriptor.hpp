#pragma once
// AddDescriptorDataPointsFilter: adds descriptor `descriptorName` with the same descriptorValues on every
// point, or overwrites one of that name and dimension.
#include <string>
#include <vector>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

class AddDescriptorFilter : public DataFilter {
 public:
  AddDescriptorFilter(std::string descriptor, std::vector<float> values)
      : descriptor_(std::move(descriptor)), values_(std::move(values)) {}
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "AddDescriptorDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;

 private:
  std::string descriptor_;
  std::vector<float> values_;  // empty: the default configuration, an error when applied
};

}  // namespace robicp
