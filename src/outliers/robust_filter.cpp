#include "robicp/outliers/robust_filter.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "robicp/outliers/weights.hpp"

#include "util/parallel.hpp"
namespace robicp {

namespace {
struct FunctionName {
  RobustFunction f;
  const char* name;
};
constexpr FunctionName kFunctions[] = {
    {RobustFunction::Cauchy, "cauchy"}, {RobustFunction::Welsch, "welsch"}, {RobustFunction::SC, "sc"},
    {RobustFunction::GM, "gm"},         {RobustFunction::Tukey, "tukey"},   {RobustFunction::Huber, "huber"},
    {RobustFunction::L1, "L1"},         {RobustFunction::L2, "L2"},         {RobustFunction::Student, "student"},
};

struct ScaleName {
  ScaleEstimator s;
  const char* name;
};
constexpr ScaleName kScales[] = {
    {ScaleEstimator::None, "none"}, {ScaleEstimator::Mad, "mad"}, {ScaleEstimator::Berg, "berg"},
    {ScaleEstimator::Std, "std"}};

std::vector<std::string> function_names() {
  std::vector<std::string> v;
  for (const auto& f : kFunctions) v.push_back(f.name);
  return v;
}
std::vector<std::string> scale_names() {
  std::vector<std::string> v;
  for (const auto& s : kScales) v.push_back(s.name);
  return v;
}

template <class Names>
std::string join(const Names& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + std::string(n.name);
  return s;
}

// Welsch's weight where it can be above the floor: exp(-88) < FLT_MIN, so beyond that weigh() clamps any
// exp to the floor, and libm's exp of a large negative argument (its underflow path) is not worth calling.
inline double welsch_above_floor(double e, double k) {
  static_assert(kMinRobustWeight > 6.1e-39f, "exp(-88) must be below the weight floor");
  const double r = e / k;
  return r * r > 88 ? 0.0 : robust::welsch(e, k);
}

// Table I's weight of function F (compile-time, so weigh<F>() inlines it).
template <RobustFunction F>
inline double weight_of(double e, double k) {
  using R = RobustFunction;
  if constexpr (F == R::L2) return robust::l2(e, k);
  else if constexpr (F == R::L1) return robust::l1(e, k);
  else if constexpr (F == R::Huber) return robust::huber(e, k);
  else if constexpr (F == R::Cauchy) return robust::cauchy(e, k);
  else if constexpr (F == R::GM) return robust::gm(e, k);
  else if constexpr (F == R::SC) return robust::sc(e, k);
  else if constexpr (F == R::Welsch) return welsch_above_floor(e, k);
  else if constexpr (F == R::Tukey) return robust::tukey(e, k);
  else return robust::student(e, k);
}

// weights[i] *= clamp(w(d[i] / s, k)), zeroed where e >= approximation.
template <RobustFunction F>
void weigh(const Eigen::ArrayXf& errors, double s, double k, double approximation, Eigen::ArrayXf& weights) {
  const Eigen::Index n = errors.size();
  const float* d = errors.data();
  float* out = weights.data();
  constexpr double lo = kMinRobustWeight, hi = std::numeric_limits<float>::max();
  // inf: off (an error of +inf keeps its weight)
  const double cut = std::isfinite(approximation) ? approximation : std::numeric_limits<double>::quiet_NaN();
  const double inv_s = 1.0 / s;  // s in [kMinScale, DBL_MAX]: finite and > 0
  parallel_ranges(n, kElementChunk, [&](Eigen::Index begin, Eigen::Index end) {  // each weight alone: any thread order
    for (Eigen::Index i = begin; i < end; ++i) {
      const double e = static_cast<double>(d[i]) * inv_s;
      double v = weight_of<F>(e, k);
      v = v > lo ? v : lo;  // also maps a NaN to lo
      v = v < hi ? v : hi;
      v = e >= cut ? 0.0 : v;  // never true for the NaN cut
      out[i] *= static_cast<float>(v);
    }
  });
}
}  // namespace

RobustFunction parse_robust_function(const std::string& name) {
  for (const auto& f : kFunctions)
    if (name == f.name) return f.f;
  throw ConfigError("RobustOutlierFilter: parameter 'robustFct' = '" + name + "' is invalid; expected one of: " +
                    join(kFunctions));
}

const char* to_string(RobustFunction f) {
  for (const auto& x : kFunctions)
    if (x.f == f) return x.name;
  return "?";
}

ScaleEstimator parse_scale_estimator(const std::string& name) {
  for (const auto& s : kScales)
    if (name == s.name) return s.s;
  throw ConfigError("RobustOutlierFilter: parameter 'scaleEstimator' = '" + name +
                    "' is invalid; expected one of: " + join(kScales));
}

const char* to_string(ScaleEstimator s) {
  for (const auto& x : kScales)
    if (x.s == s) return x.name;
  return "?";
}

double berg_tuning(RobustFunction f, double tuning) {
  switch (f) {
    case RobustFunction::Cauchy: return kBergCauchyTuning;
    case RobustFunction::Tukey: return kBergTukeyTuning;
    case RobustFunction::Huber: return kBergHuberTuning;
    default: return tuning;
  }
}

RobustOutlierFilter::RobustOutlierFilter(const RobustConfig& config)
    : config_(config),
      k_(config.scale == ScaleEstimator::Berg ? berg_tuning(config.function, config.tuning) : config.tuning) {
  if (!(config.tuning > 0) || !std::isfinite(config.tuning))
    throw ConfigError("RobustOutlierFilter: parameter 'tuning' must be a finite number > 0");
  if (config.nb_iteration_for_scale < 0)
    throw ConfigError("RobustOutlierFilter: parameter 'nbIterationForScale' must be >= 0");
  if (!(config.approximation >= 0))
    throw ConfigError("RobustOutlierFilter: parameter 'approximation' must be >= 0");
}

double RobustOutlierFilter::update_scale(const Eigen::ArrayXf& errors, OutlierState& state) const {
  if (config_.scale == ScaleEstimator::None) return state.scale = 1.0;
  const int n = config_.nb_iteration_for_scale;
  const bool fresh = std::isnan(state.scale);
  if (!fresh && n > 0 && state.iteration >= n) return state.scale;  // frozen after n iterations
  double s = 1.0;
  switch (config_.scale) {
    case ScaleEstimator::Mad: s = mad_scale(errors, state.scratch); break;
    case ScaleEstimator::Std: s = std_scale(errors); break;
    case ScaleEstimator::Berg:
      s = fresh || state.iteration == 0 ? berg_initial_scale(errors, state.scratch)
                                        : berg_next_scale(state.scale, config_.tuning);
      break;
    case ScaleEstimator::None: break;
  }
  return state.scale = usable_scale(s);
}

bool RobustOutlierFilter::refines() const {
  return config_.scale_distance == ScaleDistance::CoarseToFine && config_.distance == DistanceType::PointToPlane &&
         config_.scale != ScaleEstimator::None;
}

const Eigen::ArrayXf& RobustOutlierFilter::scale_source(const Eigen::ArrayXf& errors, const OutlierState& state) const {
  const bool wide = config_.distance == DistanceType::PointToPlane &&
                    (config_.scale_distance == ScaleDistance::PointToPoint ||
                     (config_.scale_distance == ScaleDistance::CoarseToFine && !state.refined));
  if (!wide) return errors;
  if (!state.point_to_point || state.point_to_point->size() != errors.size())
    throw Error("RobustOutlierFilter: scaleDistance needs the point-to-point distances of the same matches");
  return *state.point_to_point;
}

void RobustOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf& weights) const {
  if (weights.size() != errors.size())
    throw Error("RobustOutlierFilter: " + std::to_string(weights.size()) + " weights for " +
                std::to_string(errors.size()) + " errors");
  if (errors.size() == 0) return;
  const double s = update_scale(scale_source(errors, state), state);
  const double k = k_, a = config_.approximation;
  using R = RobustFunction;
  switch (config_.function) {
    case R::L2: return weigh<R::L2>(errors, s, k, a, weights);
    case R::L1: return weigh<R::L1>(errors, s, k, a, weights);
    case R::Huber: return weigh<R::Huber>(errors, s, k, a, weights);
    case R::Cauchy: return weigh<R::Cauchy>(errors, s, k, a, weights);
    case R::GM: return weigh<R::GM>(errors, s, k, a, weights);
    case R::SC: return weigh<R::SC>(errors, s, k, a, weights);
    case R::Welsch: return weigh<R::Welsch>(errors, s, k, a, weights);
    case R::Tukey: return weigh<R::Tukey>(errors, s, k, a, weights);
    case R::Student: return weigh<R::Student>(errors, s, k, a, weights);
  }
}

ModuleSpec RobustOutlierFilter::spec() {
  const double inf = std::numeric_limits<double>::infinity();
  return {"RobustOutlierFilter",
          "Soft rejection w(d/s, k) of Table I: M-estimators (Huber, Cauchy, GM, SC, Welsch, Tukey), L1, L2, Student; "
          "scale none, MAD, Berg or std",
          {
              choice_param("robustFct", "cauchy", function_names(),
                           "robust function (Table I); case-sensitive, as libpointmatcher"),
              double_param("tuning", 1.0,
                           "tuning parameter k of the robust function; with scaleEstimator=berg, the target scale "
                           "sigma* (k is then 4.3040 for cauchy, 7.0589 tukey, 2.0138 huber)",
                           0, inf, /*min_open=*/true, /*max_open=*/true),
              choice_param("scaleEstimator", "mad", scale_names(),
                           "scale s of e = d/s: none (s = 1), mad (sqrt of the MAD of d^2), berg (1.9 median(d), "
                           "then s <- 0.85 (s - sigma*) + sigma*), std (sqrt of the std of d^2)"),
              int_param("nbIterationForScale", 0,
                        "re-estimate the scale on the first n iterations only, then keep it; 0 = every iteration", 0,
                        100),
              choice_param("distanceType", "point2point", {"point2point", "point2plane"},
                           "error weighed: point-to-point |Tp - q| or point-to-plane |n.(Tp - q)|"),
              choice_param("scaleDistance", "weighed", {"weighed", "point2point", "coarseToFine"},
                           "with distanceType=point2plane, the scale comes from the weighed residuals, from the "
                           "point-to-point distances (as libpointmatcher), or from those until the registration "
                           "first converges, then from the residuals (coarseToFine)"),
              double_param("approximation", inf,
                           "matches with scaled error d/s >= this get weight 0 (inf: never)", 0, inf),
          }};
}

RobustConfig RobustOutlierFilter::config_from(const Params& p) {
  RobustConfig c;
  c.function = parse_robust_function(p.get_string("robustFct"));
  c.tuning = p.get_double("tuning");
  c.scale = parse_scale_estimator(p.get_string("scaleEstimator"));
  c.nb_iteration_for_scale = static_cast<int>(p.get_int("nbIterationForScale"));
  c.distance = p.get_string("distanceType") == "point2plane" ? DistanceType::PointToPlane : DistanceType::PointToPoint;
  const std::string sd = p.get_string("scaleDistance");
  c.scale_distance = sd == "point2point"    ? ScaleDistance::PointToPoint
                     : sd == "coarseToFine" ? ScaleDistance::CoarseToFine
                                            : ScaleDistance::Weighed;
  c.approximation = p.get_double("approximation");
  return c;
}

std::unique_ptr<OutlierFilter> RobustOutlierFilter::create(const Params& p) {
  return std::make_unique<RobustOutlierFilter>(config_from(p));
}

}  // namespace robicp
