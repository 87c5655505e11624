#pragma once
// MaxPointCountDataPointsFilter: a cloud of more than maxCount points is cut to maxCount points drawn uniformly.
#include <cstdint>

#include "robicp/filters/data_filter.hpp"

namespace robicp {

class MaxPointCountFilter : public DataFilter {
 public:
  explicit MaxPointCountFilter(Index max_count = 1000, std::uint64_t seed = 1);
  static ModuleSpec spec();
  static std::unique_ptr<DataFilter> create(const Params& params);
  std::string name() const override { return "MaxPointCountDataPointsFilter"; }
  void apply(PointCloud& cloud, Rng& rng) const override;
  std::uint64_t working_bytes(Index points) const override { return 8 * static_cast<std::uint64_t>(points); }

 private:
  Index max_count_;
  std::uint64_t seed_;
};

}  // namespace robicp
