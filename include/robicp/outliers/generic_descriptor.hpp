#pragma once
// GenericDescriptorOutlierFilter (libpointmatcher's name): weighs each match by a 1-row descriptor of one cloud,
// the matched reference point's or the reading point's (parameters [defaults]):
//   source            reference | reading                                                  [reference]
//   descName          the descriptor (1 row; the pipeline checks that the cloud has it)    [none]
//   useSoftThreshold  1: w = v / max v over this iteration's matches (values meant > 0)    [0]
//   useLargerThan     without soft threshold: 1 keeps v > threshold, 0 keeps v < threshold [1]
//   threshold         > 0                                                                   [0.1]
// The soft weights' maximum is over the valid matches (libpointmatcher's also counts the reading points without
// a match, with source reading); if it is not positive every weight is 0, where libpointmatcher divides by it.
#include <memory>

#include "robicp/outliers/outlier_filter.hpp"

namespace robicp {

class GenericDescriptorOutlierFilter : public OutlierFilter {
 public:
  struct Config {
    bool of_reading = false;  // source: reading (else reference)
    std::string descriptor = "none";
    bool soft = false;
    bool larger_than = true;
    double threshold = 0.1;
  };
  explicit GenericDescriptorOutlierFilter(Config config);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "GenericDescriptorOutlierFilter"; }
  MatchNeeds match_needs() const override;
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;

 private:
  Config config_;
  float threshold_;
};

}  // namespace robicp
