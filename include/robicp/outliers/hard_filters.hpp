#pragma once
// The hard-rejection modules (w in {0, 1}, see trimming.hpp) and NullOutlierFilter (L2), with
// libpointmatcher's names and parameters [defaults]:
//   NullOutlierFilter                                      w = 1 (the paper's L2)
//   MaxDistOutlierFilter         maxDist > 0 [1]           keep d <= maxDist (Table I, Max. Dist.)
//   MedianDistOutlierFilter      factor > 0 [3]            keep d^2 <= factor median(d^2) (libpointmatcher's code)
//   TrimmedDistOutlierFilter     ratio in (0, 1] [0.85]    keep the ceil(ratio n) smallest (Table I, Trimmed);
//                                                          ratio 0.5 is the paper's "Median filter"
//   VarTrimmedDistOutlierFilter  minRatio, maxRatio in (0, 1] [0.05, 0.99], minRatio <= maxRatio; lambda [2.35]
//                                                          Trimmed at the f minimizing FRMSD (Phillips 2007)
//   MinDistOutlierFilter (min_dist.hpp)                    keep d >= minDist
// All weigh point-to-point distances, like libpointmatcher's. The paper's Var. Trim. sets minRatio 0.4 and
// maxRatio 1 (the dataset's overlap range, presets.hpp). Lower bounds are > 0 where libpointmatcher's are
// >= 1e-7, and minRatio = maxRatio (a fixed trim) is accepted where libpointmatcher refuses it.
#include <memory>

#include "robicp/outliers/outlier_filter.hpp"

namespace robicp {

class NullOutlierFilter : public OutlierFilter {
 public:
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "NullOutlierFilter"; }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;
};

class MaxDistOutlierFilter : public OutlierFilter {
 public:
  explicit MaxDistOutlierFilter(double max_dist);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "MaxDistOutlierFilter"; }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;
  double max_dist() const { return max_dist_; }

 private:
  double max_dist_;
};

class MedianDistOutlierFilter : public OutlierFilter {
 public:
  explicit MedianDistOutlierFilter(double factor);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "MedianDistOutlierFilter"; }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;

 private:
  double factor_;
};

class TrimmedDistOutlierFilter : public OutlierFilter {
 public:
  explicit TrimmedDistOutlierFilter(double ratio);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "TrimmedDistOutlierFilter"; }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;

 private:
  double ratio_;
};

// Stores the chosen overlap ratio f of each iteration in state.scale (for logs and studies).
class VarTrimmedDistOutlierFilter : public OutlierFilter {
 public:
  VarTrimmedDistOutlierFilter(double min_ratio, double max_ratio, double lambda);  // ConfigError if min > max
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);
  std::string name() const override { return "VarTrimmedDistOutlierFilter"; }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;

 private:
  double min_ratio_, max_ratio_, lambda_;
};

}  // namespace robicp
