#include "robicp/outliers/hard_filters.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "outliers/filter_checks.hpp"
#include "robicp/outliers/trimming.hpp"

namespace robicp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using filter_checks::nothing_to_do;
using filter_checks::require;
using filter_checks::to_float_threshold;
}  // namespace

// ---- NullOutlierFilter ----

void NullOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState&, Eigen::ArrayXf& weights) const {
  nothing_to_do("NullOutlierFilter", errors, weights);
}

ModuleSpec NullOutlierFilter::spec() { return {"NullOutlierFilter", "No filtering: every weight 1 (the paper's L2)", {}}; }

std::unique_ptr<OutlierFilter> NullOutlierFilter::create(const Params&) {
  return std::make_unique<NullOutlierFilter>();
}

// ---- MaxDistOutlierFilter ----

MaxDistOutlierFilter::MaxDistOutlierFilter(double max_dist) : max_dist_(max_dist) {
  require(max_dist > 0, "MaxDistOutlierFilter", "parameter 'maxDist' must be > 0");
}

void MaxDistOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState&, Eigen::ArrayXf& weights) const {
  if (nothing_to_do("MaxDistOutlierFilter", errors, weights)) return;
  apply_threshold(errors, to_float_threshold(max_dist_), weights);
}

ModuleSpec MaxDistOutlierFilter::spec() {
  return {"MaxDistOutlierFilter",
          "Hard rejection of matches farther than a fixed distance (Table I, Max. Dist.)",
          {double_param("maxDist", 1.0, "keep matches with distance <= maxDist (m)", 0, kInf, true, false)}};
}

std::unique_ptr<OutlierFilter> MaxDistOutlierFilter::create(const Params& p) {
  return std::make_unique<MaxDistOutlierFilter>(p.get_double("maxDist"));
}

// ---- MedianDistOutlierFilter ----

MedianDistOutlierFilter::MedianDistOutlierFilter(double factor) : factor_(factor) {
  require(factor > 0, "MedianDistOutlierFilter", "parameter 'factor' must be > 0");
}

void MedianDistOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const {
  if (nothing_to_do("MedianDistOutlierFilter", errors, weights)) return;
  apply_threshold(errors, median_dist_threshold(errors, factor_, state.scratch), weights);
}

ModuleSpec MedianDistOutlierFilter::spec() {
  return {"MedianDistOutlierFilter",
          "Hard rejection of matches with d^2 > factor median(d^2), i.e. d > sqrt(factor) median(d), as libpointmatcher",
          {double_param("factor", 3.0, "keep d^2 <= factor * median(d^2)", 0, kInf, true, false)}};
}

std::unique_ptr<OutlierFilter> MedianDistOutlierFilter::create(const Params& p) {
  return std::make_unique<MedianDistOutlierFilter>(p.get_double("factor"));
}

// ---- TrimmedDistOutlierFilter ----

TrimmedDistOutlierFilter::TrimmedDistOutlierFilter(double ratio) : ratio_(ratio) {
  require(ratio > 0 && ratio <= 1, "TrimmedDistOutlierFilter", "parameter 'ratio' must be in (0, 1]");
}

void TrimmedDistOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState& state,
                                     Eigen::ArrayXf& weights) const {
  if (nothing_to_do("TrimmedDistOutlierFilter", errors, weights)) return;
  apply_threshold(errors, trim_threshold(errors, ratio_, state.scratch), weights);
}

ModuleSpec TrimmedDistOutlierFilter::spec() {
  return {"TrimmedDistOutlierFilter",
          "Hard rejection keeping the fraction `ratio` of matches with the smallest distances (Table I, Trimmed)",
          {double_param("ratio", 0.85, "overlap ratio f: keep the ceil(f n) smallest distances", 0, 1, true, false)}};
}

std::unique_ptr<OutlierFilter> TrimmedDistOutlierFilter::create(const Params& p) {
  return std::make_unique<TrimmedDistOutlierFilter>(p.get_double("ratio"));
}

// ---- VarTrimmedDistOutlierFilter ----

VarTrimmedDistOutlierFilter::VarTrimmedDistOutlierFilter(double min_ratio, double max_ratio, double lambda)
    : min_ratio_(min_ratio), max_ratio_(max_ratio), lambda_(lambda) {
  const char* m = "VarTrimmedDistOutlierFilter";
  require(min_ratio > 0 && min_ratio <= 1, m, "parameter 'minRatio' must be in (0, 1]");
  require(max_ratio > 0 && max_ratio <= 1, m, "parameter 'maxRatio' must be in (0, 1]");
  require(std::isfinite(lambda), m, "parameter 'lambda' must be a finite number");
  if (min_ratio > max_ratio) {
    std::ostringstream s;
    s << m << ": parameter 'minRatio' (" << min_ratio << ") must be <= parameter 'maxRatio' (" << max_ratio << ")";
    throw ConfigError(s.str());
  }
}

void VarTrimmedDistOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState& state,
                                        Eigen::ArrayXf& weights) const {
  if (nothing_to_do("VarTrimmedDistOutlierFilter", errors, weights)) return;
  const OverlapEstimate best = optimize_overlap(errors, min_ratio_, max_ratio_, lambda_, state.scratch);
  state.scale = best.ratio;
  apply_threshold(errors, best.threshold, weights);
}

ModuleSpec VarTrimmedDistOutlierFilter::spec() {
  return {"VarTrimmedDistOutlierFilter",
          "Trimmed at the overlap ratio in [minRatio, maxRatio] minimizing FRMSD = f^-lambda RMSD (Phillips 2007)",
          {double_param("minRatio", 0.05, "smallest overlap ratio f tried", 0, 1, true, false),
           double_param("maxRatio", 0.99, "largest overlap ratio f tried (>= minRatio)", 0, 1, true, false),
           double_param("lambda", 2.35, "exponent of the 1/f^lambda penalty of FRMSD", -kInf, kInf, true, true)}};
}

std::unique_ptr<OutlierFilter> VarTrimmedDistOutlierFilter::create(const Params& p) {
  return std::make_unique<VarTrimmedDistOutlierFilter>(p.get_double("minRatio"), p.get_double("maxRatio"),
                                                       p.get_double("lambda"));
}

}  // namespace robicp
