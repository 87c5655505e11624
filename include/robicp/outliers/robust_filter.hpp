#pragma once
// RobustOutlierFilter: the soft-rejection filters of the paper (M-estimators, L1, Student), libpointmatcher's
// module of that name with its parameters:
//   robustFct            cauchy | welsch | sc | gm | tukey | huber | L1 | student  (+ L2: w = 1)    [cauchy]
//                        (case-sensitive, as libpointmatcher's name table)
//   tuning               k > 0; with scaleEstimator = berg it is Berg's target scale sigma*        [1]
//   scaleEstimator       none (s = 1) | mad | berg | std  (see scale.hpp)                          [mad]
//   nbIterationForScale  the scale is re-estimated on the first n iterations only, then kept;
//                        0 = every iteration                                                      [0]
//   distanceType         point2point | point2plane: which error the pipeline passes               [point2point]
//   scaleDistance        which distances the scale is estimated from, with distanceType point2plane:    [weighed]
//                        weighed (the point-to-plane residuals), point2point (|Tp - q|, libpointmatcher's
//                        choice), coarseToFine (point2point until the registration first converges, then
//                        weighed: the wide scale's basin, then the residuals' accuracy; same iteration cap)
//   approximation        matches with scaled error e = d/s >= approximation get weight 0          [inf]
//
// Weights: w_m = max(w(d_m / s, k), FLT_MIN), then 0 where d_m / s >= approximation. The floor follows
// libpointmatcher ("zero weights are ignored [by the minimizer], we want them to be noticed by having the
// smallest value"; it uses 1e-50, not representable in float): when every match is beyond Tukey's k, or
// Welsch's weights all underflow, every weight is the same tiny value and the step is the L2 step instead
// of no step. That is the paper's "for Welsch and Tukey the performance eventually goes back down to L2" as
// k -> 0. Weights are also capped at FLT_MAX (only L1 and Student are unbounded). No NaN, no inf.
//
// Berg (libpointmatcher's constructor, OutlierFiltersImpl.cpp, `if (scaleEstimator == "berg")`): `tuning` is
// the target scale sigma*, and k is fixed from Bergstrom 2014: Cauchy 4.3040, Tukey 7.0589, Huber 2.0138.
// For the other functions libpointmatcher leaves k = tuning (= sigma*), and so does robicp. The paper's
// "Cauchy Berg" is robustFct = cauchy, scaleEstimator = berg, tuning = sigma*.
//
// Differences from libpointmatcher, all deliberate:
//  - the scale is estimated from the distances the filter weighs (point-to-plane ones with point2plane);
//    libpointmatcher always estimates it from the point-to-point distances (scaleDistance point2point);
//  - L1 caps its weight (weights.hpp) where libpointmatcher gives +inf at d = 0;
//  - the iteration count comes from OutlierState, reset per registration (libpointmatcher's filter counts
//    iterations over its whole lifetime, so Berg's s carried over from one registration to the next).
#include <limits>
#include <memory>
#include <string>

#include "robicp/outliers/outlier_filter.hpp"
#include "robicp/outliers/scale.hpp"

namespace robicp {

enum class RobustFunction { L2, L1, Huber, Cauchy, GM, SC, Welsch, Tukey, Student };
enum class ScaleDistance { Weighed, PointToPoint, CoarseToFine };

// "cauchy" -> Cauchy, ... (libpointmatcher's names); throws ConfigError naming robustFct otherwise.
RobustFunction parse_robust_function(const std::string& name);
const char* to_string(RobustFunction f);
ScaleEstimator parse_scale_estimator(const std::string& name);
const char* to_string(ScaleEstimator s);

// Bergstrom 2014's k for Berg's auto-scaler, as libpointmatcher: Cauchy 4.3040, Tukey 7.0589,
// Huber 2.0138; `tuning` unchanged for the other functions.
double berg_tuning(RobustFunction f, double tuning);
constexpr double kBergCauchyTuning = 4.3040;
constexpr double kBergTukeyTuning = 7.0589;
constexpr double kBergHuberTuning = 2.0138;

// Smallest weight RobustOutlierFilter gives (see above).
constexpr float kMinRobustWeight = std::numeric_limits<float>::min();

struct RobustConfig {
  RobustFunction function = RobustFunction::Cauchy;
  double tuning = 1.0;
  ScaleEstimator scale = ScaleEstimator::Mad;
  int nb_iteration_for_scale = 0;
  DistanceType distance = DistanceType::PointToPoint;
  ScaleDistance scale_distance = ScaleDistance::Weighed;
  double approximation = std::numeric_limits<double>::infinity();
};

class RobustOutlierFilter : public OutlierFilter {
 public:
  explicit RobustOutlierFilter(const RobustConfig& config);
  static ModuleSpec spec();
  static std::unique_ptr<OutlierFilter> create(const Params& params);  // RobustOutlierFilter(config_from(params))
  static RobustConfig config_from(const Params& params);
  std::string name() const override { return "RobustOutlierFilter"; }
  DistanceType distance_type() const override { return config_.distance; }
  // Updates state.scale (the s of this iteration), then multiplies weights.
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const override;
  // coarseToFine with point-to-plane residuals and an estimated scale (otherwise nothing would change).
  bool refines() const override;

  const RobustConfig& config() const { return config_; }
  double k() const { return k_; }  // the k of w(e, k): tuning, or Berg's constant
  // The scale s of this iteration, updating state.scale: 1 for none; re-estimated on the first
  // nbIterationForScale iterations (all if 0) and kept after; Berg: 1.9 median(d) on iteration 0, then
  // s <- 0.85 (s - sigma*) + sigma*. Always >= kMinScale and finite.
  double update_scale(const Eigen::ArrayXf& errors, OutlierState& state) const;
  // What the scale is estimated from this iteration: `errors`, or state.point_to_point (see scaleDistance).
  const Eigen::ArrayXf& scale_source(const Eigen::ArrayXf& errors, const OutlierState& state) const;

 private:
  RobustConfig config_;
  double k_;
};

}  // namespace robicp
