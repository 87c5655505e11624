// Stage 3 tests: Table I's weight functions, scale estimators, hard rejection, the modules and their registry.
// Every expected value is written here independently of the code under test (closed forms, hand-computed
// samples, brute force), never copied from its output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "../src/outliers/select.hpp"
#include "robicp/outliers/hard_filters.hpp"
#include "robicp/outliers/outlier_filter.hpp"
#include "robicp/outliers/robust_filter.hpp"
#include "robicp/outliers/scale.hpp"
#include "robicp/outliers/trimming.hpp"
#include "robicp/outliers/weights.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/util/random.hpp"

namespace robicp {
namespace {

using Fn = std::function<double(double, double)>;
constexpr double kFloatMax = std::numeric_limits<float>::max();

// ---- Table I, written out again independently (pow, no rewriting) ----
double t_huber(double e, double k) { return std::abs(e) <= k ? 1.0 : k / std::abs(e); }
double t_cauchy(double e, double k) { return 1.0 / (1.0 + std::pow(e / k, 2)); }
double t_gm(double e, double k) { return k * k / std::pow(k + e * e, 2); }
double t_sc(double e, double k) { return e * e <= k ? 1.0 : 4 * k * k / std::pow(k + e * e, 2); }
double t_welsch(double e, double k) { return std::exp(-std::pow(e / k, 2)); }
double t_tukey(double e, double k) { return std::abs(e) <= k ? std::pow(1 - std::pow(e / k, 2), 2) : 0.0; }
double t_student(double e, double k) { return (k + 3) * std::pow(1 + e * e / k, -(k + 3) / 2) / (k + e * e); }
double t_maxdist(double e, double k) { return std::abs(e) <= k ? 1.0 : 0.0; }

struct Named {
  const char* name;
  Fn code, closed;
};
std::vector<Named> weight_pairs() {
  return {
      {"huber", robust::huber<double>, t_huber},       {"cauchy", robust::cauchy<double>, t_cauchy},
      {"gm", robust::gm<double>, t_gm},                {"sc", robust::sc<double>, t_sc},
      {"welsch", robust::welsch<double>, t_welsch},    {"tukey", robust::tukey<double>, t_tukey},
      {"student", robust::student<double>, t_student}, {"maxdist", robust::maxdist<double>, t_maxdist},
  };
}

Eigen::ArrayXf array(std::vector<float> v) { return Eigen::Map<Eigen::ArrayXf>(v.data(), static_cast<Eigen::Index>(v.size())); }

Eigen::ArrayXf random_errors(Eigen::Index n, std::uint64_t seed, double lo = 0.0, double hi = 1.0) {
  Rng rng(seed);
  Eigen::ArrayXf e(n);
  for (Eigen::Index i = 0; i < n; ++i) e[i] = static_cast<float>(rng.uniform(lo, hi));
  return e;
}

Registry<OutlierFilter> make_registry() {
  Registry<OutlierFilter> r("outlier filter");
  register_outlier_filters(r);
  return r;
}

// Weights of one fresh application (iteration 0).
Eigen::ArrayXf weights_of(const OutlierFilter& f, const Eigen::ArrayXf& errors) {
  OutlierState state;
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(errors.size());
  f.apply(errors, state, w);
  return w;
}

std::unique_ptr<OutlierFilter> create(const std::string& module, const std::map<std::string, std::string>& params) {
  static const Registry<OutlierFilter> registry = make_registry();
  return registry.create(module, params);
}

// ================================================================= weight functions

TEST(Weights, MatchTableIClosedForms) {
  const double es[] = {0, 0.01, 0.1, 0.5, 0.99, 1, 1.7, 2, 3.3, 10, 100, -0.4, -2.5};
  const double ks[] = {1e-3, 0.05, 0.33, 1, 2, 4.3040, 11.72, 100};
  for (const auto& p : weight_pairs())
    for (double k : ks)
      for (double e : es) {
        const double expected = p.closed(e, k), got = p.code(e, k);
        EXPECT_NEAR(got, expected, 1e-12 * std::max(1.0, std::abs(expected))) << p.name << " e=" << e << " k=" << k;
      }
  for (double e : es) {
    EXPECT_EQ(robust::l2(e), 1.0);
    if (e != 0) {
      EXPECT_DOUBLE_EQ(robust::l1(e), 1.0 / std::abs(e)) << e;
    }
  }
}

TEST(Weights, L1IsFiniteAtZeroAndCappedByItsEpsilon) {
  EXPECT_TRUE(std::isfinite(robust::l1(0.0)));
  EXPECT_DOUBLE_EQ(robust::l1(0.0), 1.0 / robust::kL1MinError);
  EXPECT_DOUBLE_EQ(robust::l1(robust::kL1MinError / 2), 1.0 / robust::kL1MinError);
  EXPECT_TRUE(std::isfinite(robust::l1(0.0f)));
}

// w(e) = rho'(e) / e (paper, "Soft Rejection and M-estimators"), with rho' by central differences.
// Table I's GM and Tukey costs are off by a constant from their weights: d/de [(e^2/2)/(k+e^2)] / e =
// k/(k+e^2)^2 = w/k, and d/de [k^2 (1-(1-u)^3)/2] / e = 3 (1-u)^2 = 3 w (u = (e/k)^2). Harmless for IRLS.
TEST(Weights, AreDerivativeOfCostOverError) {
  struct Case {
    const char* name;
    Fn w, rho;
    std::function<double(double)> factor;  // w = factor(k) * rho'(e) / e
  };
  const auto one = [](double) { return 1.0; };
  const std::vector<Case> cases = {
      {"L2", robust::l2<double>, robust::rho_l2<double>, one},
      {"L1", robust::l1<double>, robust::rho_l1<double>, one},
      {"Huber", robust::huber<double>, robust::rho_huber<double>, one},
      {"Cauchy", robust::cauchy<double>, robust::rho_cauchy<double>, one},
      {"GM", robust::gm<double>, robust::rho_gm<double>, [](double k) { return k; }},
      {"SC", robust::sc<double>, robust::rho_sc<double>, one},
      {"Welsch", robust::welsch<double>, robust::rho_welsch<double>, one},
      {"Tukey", robust::tukey<double>, robust::rho_tukey<double>, [](double) { return 1.0 / 3.0; }},
      {"MaxDist", robust::maxdist<double>, robust::rho_maxdist<double>, one},
  };
  const double es[] = {0.03, 0.3, 0.7, 1.3, 2.9, 7.1, -0.6, -3.7};
  const double ks[] = {0.5, 1, 2, 4.3};
  for (const auto& c : cases)
    for (double k : ks)
      for (double e : es) {
        // Skip the kinks (|e| = k for Huber, Tukey, Max. Dist.; e^2 = k for SC).
        if (std::abs(std::abs(e) - k) < 1e-2 || std::abs(e * e - k) < 1e-2) continue;
        const double h = 1e-5 * std::max(1.0, std::abs(e));
        const double drho = (c.rho(e + h, k) - c.rho(e - h, k)) / (2 * h);
        const double expected = c.factor(k) * drho / e;
        EXPECT_NEAR(c.w(e, k), expected, 1e-6 * std::max(1.0, std::abs(expected))) << c.name << " e=" << e << " k=" << k;
      }
}

TEST(Weights, CostsAreContinuousAtTheirBranchPoints) {
  for (double k : {0.5, 1.0, 2.0, 4.3}) {
    const double eps = 1e-9;
    EXPECT_NEAR(robust::rho_huber(k - eps, k), robust::rho_huber(k + eps, k), 1e-7);
    EXPECT_NEAR(robust::rho_tukey(k - eps, k), robust::rho_tukey(k + eps, k), 1e-7);
    EXPECT_NEAR(robust::rho_maxdist(k - eps, k), robust::rho_maxdist(k + eps, k), 1e-7);
    const double r = std::sqrt(k);
    EXPECT_NEAR(robust::rho_sc(r - eps, k), robust::rho_sc(r + eps, k), 1e-7);
  }
}

// As k -> inf, w -> 1 for Huber, Cauchy, SC, Welsch, Tukey (the paper: filtering is disabled).
TEST(Weights, TendToOneForLargeK) {
  const std::vector<std::pair<const char*, Fn>> fns = {{"huber", robust::huber<double>},
                                                       {"cauchy", robust::cauchy<double>},
                                                       {"sc", robust::sc<double>},
                                                       {"welsch", robust::welsch<double>},
                                                       {"tukey", robust::tukey<double>}};
  for (const auto& [name, w] : fns)
    for (double e : {0.5, 1.0, 3.0, 10.0}) {
      double previous_gap = 2;
      for (double k : {1e1, 1e2, 1e4, 1e6, 1e8}) {
        const double gap = 1 - w(e, k);
        EXPECT_GE(gap, 0) << name;
        EXPECT_LE(gap, previous_gap) << name << " e=" << e << " k=" << k;
        previous_gap = gap;
      }
      EXPECT_LT(previous_gap, 1e-6) << name << " e=" << e;
    }
}

// GM, k^2/(k+e^2)^2 = 1/(1+e^2/k)^2, also tends to 1 for fixed e, but only as 1 - w ~ 2 e^2 / k, where
// Cauchy and Welsch go as e^2 / k^2. Over the paper's sampled k <= 100 GM therefore still rejects at
// scaled errors e ~ 10 (w = 1/4 at e = 10, k = 100, against Cauchy's 1/1.01): the reason GM's curve does
// not join L2 in the paper's Fig. 3, not a different limit.
TEST(Weights, GemanMcClureTendsToOneOnlyAsOneOverK) {
  for (double e : {0.5, 1.0, 3.0, 10.0}) {
    EXPECT_NEAR(robust::gm(e, 1e8), 1.0, 1e-5);
    const double k = 1e6, kc = 1e4;  // large, but 1 - w still well above rounding
    EXPECT_NEAR(k * (1 - robust::gm(e, k)) / (2 * e * e), 1.0, 1e-3) << e;
    EXPECT_NEAR(kc * kc * (1 - robust::cauchy(e, kc)) / (e * e), 1.0, 1e-3) << e;  // Cauchy: 1/k^2
  }
  EXPECT_NEAR(robust::gm(10.0, 100.0), 0.25, 1e-12);
  EXPECT_GT(robust::cauchy(10.0, 100.0), 0.99);
  EXPECT_GT(robust::welsch(10.0, 100.0), 0.99);
}

// Student (Table I, d = 3): (k+3)/(k+e^2) -> 1 but (1+e^2/k)^(-(k+3)/2) -> exp(-e^2/2), so w -> exp(-e^2/2),
// the Gaussian kernel, not 1 (close to 1 only for |e| << 1, e.g. unscaled errors of a few cm).
TEST(Weights, StudentTendsToGaussianKernelForLargeK) {
  for (double e : {0.0, 0.1, 0.5, 1.0, 2.0, 3.0}) {
    EXPECT_NEAR(robust::student(e, 1e9), std::exp(-e * e / 2), 1e-6) << e;
  }
  EXPECT_LT(robust::student(1.0, 1e9), 0.61);
  EXPECT_DOUBLE_EQ(robust::student(0.0, 2.0), (2.0 + 3) / 2.0);  // w(0) = (k+3)/k
}

// Crispness: RQE's cost exp(-e*^2 / (4 sigma^2)) is Welsch with k = 2 and s = sigma, up to an affine change:
// rho_welsch(e*/sigma; 2) = a - b rho_rqe(e*) with fixed a, b > 0 (here a = b = 2).
TEST(Weights, WelschWithK2IsRenyiQuadraticEntropyCost) {
  for (double sigma : {0.01, 0.1, 0.5, 2.0}) {
    const auto rqe = [sigma](double e) { return std::exp(-e * e / (4 * sigma * sigma)); };
    const auto welsch = [sigma](double e) { return robust::rho_welsch(e / sigma, 2.0); };
    // Fit a, b on two errors, then check every other.
    const double e1 = 0.3 * sigma, e2 = 1.7 * sigma;
    const double b = (welsch(e2) - welsch(e1)) / (rqe(e1) - rqe(e2)), a = welsch(e1) + b * rqe(e1);
    EXPECT_GT(b, 0);
    EXPECT_NEAR(a, 2.0, 1e-9);
    EXPECT_NEAR(b, 2.0, 1e-9);
    for (double t = 0; t <= 8; t += 0.05) {
      const double e = t * sigma;
      EXPECT_NEAR(welsch(e), a - b * rqe(e), 1e-9) << sigma << " " << e;
      EXPECT_NEAR(robust::welsch(e / sigma, 2.0), rqe(e), 1e-12);  // and the weight is the RQE kernel itself
    }
  }
}

TEST(Weights, FiniteAndNonNegativeOnExtremes) {
  const double es[] = {0, 1e-300, 1e-30, 1, 1e30, 1e300, std::numeric_limits<double>::max(),
                       std::numeric_limits<double>::infinity()};
  const double ks[] = {1e-300, 1e-12, 1, 1e12, 1e300};
  for (const auto& p : weight_pairs())
    for (double k : ks)
      for (double e : es) {
        const double w = p.code(e, k);
        EXPECT_FALSE(std::isnan(w)) << p.name << " e=" << e << " k=" << k;
        EXPECT_GE(w, 0) << p.name;
        if (std::string(p.name) != "student") {
          EXPECT_LE(w, 1.0) << p.name << " e=" << e << " k=" << k;
        }
      }
  EXPECT_EQ(robust::cauchy(std::numeric_limits<double>::infinity(), 1.0), 0.0);
}

// ================================================================= scale estimators

TEST(Scale, MedianAndMadOfHandComputedSamples) {
  std::vector<float> scratch;
  // {1, 2, 3, 4, 10}: median 3; |x - 3| = {2, 1, 0, 1, 7} -> median 1.
  EXPECT_DOUBLE_EQ(median(array({4, 10, 1, 3, 2}), scratch), 3.0);
  EXPECT_DOUBLE_EQ(median_abs_deviation(array({4, 10, 1, 3, 2}), scratch), 1.0);
  // Even n, libpointmatcher's upper median: {1, 2, 4, 8} -> 4; |x - 4| = {3, 2, 0, 4} -> upper median 3
  // (averaging conventions would give 3 and 1.5).
  EXPECT_DOUBLE_EQ(median(array({8, 1, 4, 2}), scratch), 4.0);
  EXPECT_DOUBLE_EQ(median_abs_deviation(array({8, 1, 4, 2}), scratch), 3.0);
  EXPECT_DOUBLE_EQ(median(array({7}), scratch), 7.0);
  EXPECT_DOUBLE_EQ(median_abs_deviation(array({7}), scratch), 0.0);
}

TEST(Scale, MadScaleIsSqrtOfMadOfSquaredDistances) {
  std::vector<float> scratch;
  // d = {1, 2, 3, 4, 10}: d^2 = {1, 4, 9, 16, 100}, median 9, |d^2 - 9| = {8, 5, 0, 7, 91} -> 7: s = sqrt(7).
  EXPECT_NEAR(mad_scale(array({3, 1, 10, 2, 4}), scratch), std::sqrt(7.0), 1e-6);
  // It is not median(|d - median(d)|) = 1.
  // d = {0.1, 0.2, 0.4, 0.8}: d^2 = {.01, .04, .16, .64}, upper median .16, |.| = {.15, .12, 0, .48} -> .15.
  EXPECT_NEAR(mad_scale(array({0.8f, 0.1f, 0.4f, 0.2f}), scratch), std::sqrt(0.15), 1e-6);
  // Same values on a random sample: median_i sqrt|d_i^2 - m^2| against MAD of the squares directly.
  const Eigen::ArrayXf d = random_errors(1001, 7, 0, 3);
  const Eigen::ArrayXf d2 = d.square();
  EXPECT_NEAR(mad_scale(d, scratch), std::sqrt(median_abs_deviation(d2, scratch)), 1e-5);
}

TEST(Scale, StdScaleIsSqrtOfSampleStdOfSquares) {
  // d^2 = {1, 4, 9}: mean 14/3, sample variance ((1-14/3)^2 + (4-14/3)^2 + (9-14/3)^2) / 2.
  const double m = 14.0 / 3;
  const double var = (std::pow(1 - m, 2) + std::pow(4 - m, 2) + std::pow(9 - m, 2)) / 2;
  EXPECT_NEAR(std_scale(array({1, 2, 3})), std::sqrt(std::sqrt(var)), 1e-12);
  EXPECT_EQ(std_scale(array({5})), 0.0);
}

TEST(Scale, UsableScaleIsPositiveAndFinite) {
  EXPECT_EQ(usable_scale(0), kMinScale);
  EXPECT_EQ(usable_scale(-1), kMinScale);
  EXPECT_EQ(usable_scale(std::nan("")), kMinScale);
  EXPECT_TRUE(std::isfinite(usable_scale(std::numeric_limits<double>::infinity())));
  EXPECT_EQ(usable_scale(0.25), 0.25);
}

TEST(Scale, BergFollowsItsRecursionAndConvergesToTarget) {
  const Eigen::ArrayXf d = array({1, 2, 3, 4, 10});  // median 3: s0 = 1.9 * 3
  const double sigma = 0.05;
  RobustConfig c;
  c.scale = ScaleEstimator::Berg;
  c.tuning = sigma;
  const RobustOutlierFilter f(c);
  EXPECT_DOUBLE_EQ(f.k(), 4.3040);  // Cauchy Berg, Bergstrom 2014
  OutlierState state;
  double expected = 1.9 * 3;
  for (int it = 0; it < 120; ++it) {
    state.iteration = it;
    Eigen::ArrayXf w = Eigen::ArrayXf::Ones(d.size());
    f.apply(d, state, w);
    if (it > 0) expected = 0.85 * (expected - sigma) + sigma;
    ASSERT_NEAR(state.scale, expected, 1e-12 * expected) << it;
    for (Eigen::Index i = 0; i < d.size(); ++i)  // Cauchy with k = 4.304 on e = d / s
      ASSERT_NEAR(w[i], t_cauchy(d[i] / expected, 4.3040), 1e-6) << it;
  }
  EXPECT_NEAR(state.scale, sigma, 1e-7);
}

TEST(Scale, BergTuningFollowsLibpointmatcher) {
  EXPECT_DOUBLE_EQ(berg_tuning(RobustFunction::Cauchy, 0.3), 4.3040);
  EXPECT_DOUBLE_EQ(berg_tuning(RobustFunction::Tukey, 0.3), 7.0589);
  EXPECT_DOUBLE_EQ(berg_tuning(RobustFunction::Huber, 0.3), 2.0138);
  EXPECT_DOUBLE_EQ(berg_tuning(RobustFunction::Welsch, 0.3), 0.3);  // libpointmatcher leaves k = tuning
  RobustConfig c;
  c.function = RobustFunction::Cauchy;
  c.tuning = 0.3;
  EXPECT_DOUBLE_EQ(RobustOutlierFilter(c).k(), 0.3);  // mad: k is the tuning
}

TEST(Scale, NbIterationForScaleFreezesTheScale) {
  RobustConfig c;  // cauchy, mad
  c.nb_iteration_for_scale = 2;
  const RobustOutlierFilter f(c);
  OutlierState state;
  std::vector<double> scales;
  std::vector<float> scratch;
  for (int it = 0; it < 5; ++it) {
    const Eigen::ArrayXf d = random_errors(201, 100 + static_cast<std::uint64_t>(it), 0, 1.0 + it);
    state.iteration = it;
    Eigen::ArrayXf w = Eigen::ArrayXf::Ones(d.size());
    f.apply(d, state, w);
    scales.push_back(state.scale);
    if (it < 2) {
      EXPECT_NEAR(state.scale, mad_scale(d, scratch), 1e-9) << it;
    }
  }
  EXPECT_NE(scales[0], scales[1]);
  EXPECT_EQ(scales[2], scales[1]);
  EXPECT_EQ(scales[4], scales[1]);

  c.nb_iteration_for_scale = 0;  // every iteration
  const RobustOutlierFilter g(c);
  OutlierState s2;
  for (int it = 0; it < 4; ++it) {
    const Eigen::ArrayXf d = random_errors(201, 200 + static_cast<std::uint64_t>(it), 0, 1.0 + it);
    s2.iteration = it;
    Eigen::ArrayXf w = Eigen::ArrayXf::Ones(d.size());
    g.apply(d, s2, w);
    EXPECT_NEAR(s2.scale, mad_scale(d, scratch), 1e-9) << it;
  }
}

// ================================================================= hard rejection

TEST(Trimming, CountIsCeilOfRatioTimesN) {
  struct Case {
    double ratio;
    Eigen::Index n, expected;
  };
  const Case cases[] = {
      {0.07, 100, 7},    // 0.07 * 100 = 7.000000000000001 in binary: still 7
      {0.85, 100, 85},  {0.855, 100, 86}, {0.5, 7, 4},     {0.5, 8, 4},        {1e-4, 1000, 1},
      {1.0, 1000, 1000}, {0.68, 57, 39},  {0.3, 10, 3},    {0.999, 3, 3},      {0.2, 1, 1},
  };
  for (const auto& c : cases) EXPECT_EQ(trim_count(c.ratio, c.n), c.expected) << c.ratio << " " << c.n;
}

TEST(Trimming, TrimmedKeepsExactlyTheSmallest) {
  for (Eigen::Index n : {1, 2, 7, 100, 1000, 5003})
    for (double ratio : {1e-4, 0.07, 0.3, 0.5, 0.68, 0.85, 1.0}) {
      const Eigen::ArrayXf d = random_errors(n, 1000 + static_cast<std::uint64_t>(n), 0, 5);
      const auto f = create("TrimmedDistOutlierFilter", {{"ratio", std::to_string(ratio)}});
      const Eigen::ArrayXf w = weights_of(*f, d);
      const Eigen::Index expected = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::ceil(ratio * n - 1e-9)));
      EXPECT_EQ((w == 1).count(), expected) << n << " " << ratio;
      EXPECT_EQ((w == 1).count() + (w == 0).count(), n);
      float max_kept = -1, min_rejected = std::numeric_limits<float>::infinity();
      for (Eigen::Index i = 0; i < n; ++i) {
        if (w[i] == 1) max_kept = std::max(max_kept, d[i]);
        else min_rejected = std::min(min_rejected, d[i]);
      }
      EXPECT_LT(max_kept, min_rejected);
    }
}

TEST(Trimming, MedianIsTrimAtHalf) {
  const PaperFilter m = paper_filter("Median", 0);
  EXPECT_EQ(m.module, "TrimmedDistOutlierFilter");
  const Eigen::ArrayXf d = random_errors(101, 5);
  const Eigen::ArrayXf w = weights_of(*create(m.module, m.params), d);
  EXPECT_EQ((w == 1).count(), 51);  // ceil(50.5)
}

TEST(Trimming, MaxDistKeepsAtMostMaxDist) {
  const Eigen::ArrayXf d = array({0.1f, 0.39f, 0.4f, 0.41f, 2.f, 0.f});
  const Eigen::ArrayXf w = weights_of(*create("MaxDistOutlierFilter", {{"maxDist", "0.4"}}), d);
  const float expected[] = {1, 1, 1, 0, 0, 1};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(w[i], expected[i]) << i;
}

TEST(Trimming, MedianDistRejectsAboveFactorTimesMedianOfSquares) {
  // Sorted d = {1, 2, 3, 4, 5.1, 5.3, 10}: median(d^2) = 16; factor 3 keeps d^2 <= 48, i.e. d <= 6.93
  // (not d <= 3 * 4 = 12: libpointmatcher's distances are squared).
  const Eigen::ArrayXf d = array({1, 2, 3, 4, 10, 5.1f, 5.3f});
  const Eigen::ArrayXf w = weights_of(*create("MedianDistOutlierFilter", {{"factor", "3"}}), d);
  const float expected[] = {1, 1, 1, 1, 0, 1, 1};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(w[i], expected[i]) << i;
  const Eigen::ArrayXf d2 = array({1, 2, 3, 4, 10, 5.1f, 7.f});  // 49 > 48
  EXPECT_EQ(weights_of(*create("MedianDistOutlierFilter", {{"factor", "3"}}), d2)[6], 0.f);
}

// Brute force: FRMSD(f) = f^-lambda sqrt(mean of the m smallest d^2), f = m/n, every m in range.
TEST(VarTrimmed, PicksTheOverlapMinimizingFrmsdByBruteForce) {
  struct Case {
    double min_ratio, max_ratio, lambda;
    Eigen::Index lo, hi;  // m range for n = 400, by hand
  };
  const Case cases[] = {{0.4, 1.0, 2.35, 160, 400},
                        {0.05, 0.99, 0.8, 20, 396},
                        {0.4, 1.0, 5.0, 160, 400},
                        {0.25, 0.6, 1.5, 100, 240},
                        {0.5, 0.5, 2.0, 200, 200}};
  const Eigen::Index n = 400;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    // A mixture: half-normal inliers and a spread of outliers.
    Rng rng(seed);
    Eigen::ArrayXf d(n);
    for (Eigen::Index i = 0; i < n; ++i)
      d[i] = static_cast<float>(rng.uniform() < 0.7 ? std::abs(0.05 * rng.normal()) : rng.uniform(0.1, 3.0));
    std::vector<double> sorted(d.data(), d.data() + n);
    std::sort(sorted.begin(), sorted.end());
    for (const auto& c : cases) {
      Eigen::Index best_m = -1;
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index m = c.lo; m <= c.hi; ++m) {
        double sum = 0;
        for (Eigen::Index i = 0; i < m; ++i) sum += sorted[static_cast<size_t>(i)] * sorted[static_cast<size_t>(i)];
        const double frmsd = std::pow(static_cast<double>(m) / n, -c.lambda) * std::sqrt(sum / static_cast<double>(m));
        if (frmsd < best) best = frmsd, best_m = m;
      }
      std::vector<float> scratch;
      const OverlapEstimate est = optimize_overlap(d, c.min_ratio, c.max_ratio, c.lambda, scratch);
      EXPECT_EQ(est.count, best_m) << seed << " lambda " << c.lambda;
      EXPECT_NEAR(est.frmsd, best, 1e-9 * best);
      EXPECT_DOUBLE_EQ(est.ratio, static_cast<double>(best_m) / n);

      const auto f = create("VarTrimmedDistOutlierFilter", {{"minRatio", std::to_string(c.min_ratio)},
                                                            {"maxRatio", std::to_string(c.max_ratio)},
                                                            {"lambda", std::to_string(c.lambda)}});
      OutlierState state;
      Eigen::ArrayXf w = Eigen::ArrayXf::Ones(n);
      f->apply(d, state, w);
      EXPECT_EQ((w == 1).count(), best_m);
      EXPECT_EQ((w == 0).count(), n - best_m);
      EXPECT_DOUBLE_EQ(state.scale, static_cast<double>(best_m) / n);  // the chosen ratio
    }
  }
}

TEST(VarTrimmed, FindsSixtyPercentInliers) {
  const Eigen::Index n = 1000, inliers = 600;
  Rng rng(42);
  Eigen::ArrayXf d(n);
  for (Eigen::Index i = 0; i < n; ++i)
    d[i] = static_cast<float>(i < inliers ? std::abs(0.02 * rng.normal()) : rng.uniform(0.5, 2.0));
  const auto f = create("VarTrimmedDistOutlierFilter", {{"minRatio", "0.4"}, {"maxRatio", "1"}});  // lambda 2.35
  OutlierState state;
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(n);
  f->apply(d, state, w);
  EXPECT_NEAR(state.scale, 0.6, 0.02);
  EXPECT_EQ(w.tail(n - inliers).sum(), 0.f);   // no outlier kept
  EXPECT_GT(w.head(inliers).sum(), 0.95f * inliers);
}

// ================================================================= modules

// The module's weights are Table I's closed forms on e = d / s (s = 1 with scaleEstimator none).
TEST(Robust, ModuleWeightsAreTheNamedFunction) {
  const std::vector<std::pair<std::string, Fn>> fns = {
      {"cauchy", t_cauchy}, {"welsch", t_welsch}, {"sc", t_sc}, {"gm", t_gm},
      {"tukey", t_tukey},   {"huber", t_huber},   {"student", t_student},
      {"L1", [](double e, double) { return 1 / std::max(e, 1e-6); }},
      {"L2", [](double, double) { return 1.0; }}};
  const Eigen::ArrayXf d = random_errors(300, 9, 0, 3);
  for (const auto& [name, w] : fns)
    for (double k : {0.2, 1.0, 2.53}) {
      const Eigen::ArrayXf got =
          weights_of(*create("RobustOutlierFilter", {{"robustFct", name}, {"tuning", std::to_string(k)},
                                                      {"scaleEstimator", "none"}}), d);
      for (Eigen::Index i = 0; i < d.size(); ++i) {
        const double expected = std::max(w(d[i], k), static_cast<double>(std::numeric_limits<float>::min()));
        ASSERT_NEAR(got[i], expected, 1e-5 * std::max(1.0, expected)) << name << " k=" << k << " d=" << d[i];
      }
    }
}

TEST(Robust, MadModuleScalesByHandComputedMad) {
  // d = {1, 2, 3, 4, 10}: s = sqrt(7) (see Scale.MadScaleIsSqrtOfMadOfSquaredDistances); Cauchy k = 0.8.
  const Eigen::ArrayXf d = array({1, 2, 3, 4, 10});
  const auto f = create("RobustOutlierFilter", {{"robustFct", "cauchy"}, {"tuning", "0.8"}});  // mad default
  OutlierState state;
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(5);
  f->apply(d, state, w);
  EXPECT_NEAR(state.scale, std::sqrt(7.0), 1e-6);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[i], t_cauchy(d[i] / std::sqrt(7.0), 0.8), 1e-6) << i;
}

TEST(Robust, ApproximationZeroesLargeScaledErrors) {
  const Eigen::ArrayXf d = array({0.1f, 0.49f, 0.5f, 0.51f, 3.f});
  const Eigen::ArrayXf w = weights_of(*create("RobustOutlierFilter", {{"robustFct", "cauchy"}, {"tuning", "1"},
                                                                      {"scaleEstimator", "none"},
                                                                      {"approximation", "0.5"}}), d);
  EXPECT_GT(w[0], 0);
  EXPECT_GT(w[1], 0);
  EXPECT_EQ(w[2], 0);  // e >= approximation
  EXPECT_EQ(w[3], 0);
  EXPECT_EQ(w[4], 0);
}

// Tukey beyond k for every match: every weight is the same floor, so the minimizer takes the L2 step.
TEST(Robust, WeightsAreFlooredLikeLibpointmatcher) {
  const Eigen::ArrayXf d = random_errors(100, 3, 1, 2);
  for (const char* fct : {"tukey", "welsch"}) {
    const Eigen::ArrayXf w = weights_of(
        *create("RobustOutlierFilter", {{"robustFct", fct}, {"tuning", "1e-3"}, {"scaleEstimator", "none"}}), d);
    EXPECT_TRUE((w == std::numeric_limits<float>::min()).all()) << fct;
  }
}

TEST(Robust, DistanceTypeParameter) {
  EXPECT_EQ(create("RobustOutlierFilter", {})->distance_type(), DistanceType::PointToPoint);
  EXPECT_EQ(create("RobustOutlierFilter", {{"distanceType", "point2plane"}})->distance_type(),
            DistanceType::PointToPlane);
  EXPECT_EQ(create("TrimmedDistOutlierFilter", {})->distance_type(), DistanceType::PointToPoint);
}

// Residuals d = {1, 2, 3, 4, 10} (MAD scale sqrt 7), point-to-point distances p = 2 d (scale 2 sqrt 7).
TEST(Robust, ScaleDistanceChoosesWhatTheScaleComesFrom) {
  const Eigen::ArrayXf d = array({1, 2, 3, 4, 10});
  const Eigen::ArrayXf p = 2 * d;
  struct Case {
    const char* scale_distance;
    bool refined;
    double expected_scale;
  };
  const double s = std::sqrt(7.0);
  for (const Case c : {Case{"weighed", false, s}, Case{"point2point", false, 2 * s}, Case{"point2point", true, 2 * s},
                       Case{"coarseToFine", false, 2 * s}, Case{"coarseToFine", true, s}}) {
    const auto f = create("RobustOutlierFilter", {{"robustFct", "cauchy"}, {"tuning", "0.8"},
                                                  {"distanceType", "point2plane"},
                                                  {"scaleDistance", c.scale_distance}});
    OutlierState state;
    state.point_to_point = &p;
    state.refined = c.refined;
    Eigen::ArrayXf w = Eigen::ArrayXf::Ones(5);
    f->apply(d, state, w);
    EXPECT_NEAR(state.scale, c.expected_scale, 1e-6) << c.scale_distance << " refined " << c.refined;
    for (int i = 0; i < 5; ++i)  // the weights are of the residuals whatever the scale's source
      EXPECT_NEAR(w[i], t_cauchy(d[i] / c.expected_scale, 0.8), 1e-6) << c.scale_distance << " " << i;
  }
}

TEST(Robust, OnlyCoarseToFineWithResidualsAndAScaleRefines) {
  const auto refines = [](std::map<std::string, std::string> params) {
    return create("RobustOutlierFilter", params)->refines();
  };
  EXPECT_TRUE(refines({{"distanceType", "point2plane"}, {"scaleDistance", "coarseToFine"}}));
  EXPECT_TRUE(refines({{"distanceType", "point2plane"}, {"scaleDistance", "coarseToFine"}, {"scaleEstimator", "berg"}}));
  EXPECT_FALSE(refines({{"distanceType", "point2point"}, {"scaleDistance", "coarseToFine"}}));  // same distances
  EXPECT_FALSE(refines({{"distanceType", "point2plane"}, {"scaleDistance", "coarseToFine"}, {"scaleEstimator", "none"}}));
  EXPECT_FALSE(refines({{"distanceType", "point2plane"}, {"scaleDistance", "point2point"}}));
  EXPECT_FALSE(refines({{"distanceType", "point2plane"}}));
  EXPECT_FALSE(create("TrimmedDistOutlierFilter", {})->refines());
}

TEST(Robust, ScaleFromPointToPointNeedsThoseDistances) {
  const auto f = create("RobustOutlierFilter", {{"distanceType", "point2plane"}, {"scaleDistance", "point2point"}});
  const Eigen::ArrayXf d = array({1, 2, 3});
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(3);
  OutlierState state;  // no point_to_point given
  EXPECT_THROW(f->apply(d, state, w), Error);
  const Eigen::ArrayXf shorter = array({1, 2});
  state.point_to_point = &shorter;
  EXPECT_THROW(f->apply(d, state, w), Error);
}

TEST(Modules, ChainedFiltersMultiplyWeights) {
  const Eigen::ArrayXf d = random_errors(500, 11, 0, 2);
  const std::vector<std::pair<std::string, std::map<std::string, std::string>>> chain = {
      {"RobustOutlierFilter", {{"robustFct", "cauchy"}, {"tuning", "0.8"}}},
      {"TrimmedDistOutlierFilter", {{"ratio", "0.9"}}},
      {"RobustOutlierFilter", {{"robustFct", "huber"}, {"tuning", "0.5"}, {"scaleEstimator", "none"}}},
      {"MaxDistOutlierFilter", {{"maxDist", "1.5"}}}};
  Eigen::ArrayXf product = Eigen::ArrayXf::Ones(d.size()), chained = Eigen::ArrayXf::Ones(d.size());
  std::vector<OutlierState> states(chain.size());
  for (size_t i = 0; i < chain.size(); ++i) {
    const auto f = create(chain[i].first, chain[i].second);
    product *= weights_of(*f, d);
    f->apply(d, states[i], chained);
  }
  for (Eigen::Index i = 0; i < d.size(); ++i) EXPECT_FLOAT_EQ(chained[i], product[i]);
  EXPECT_GT((chained == 0).count(), 0);
  EXPECT_GT((chained > 0 && chained < 1).count(), 0);
}

TEST(Modules, RegistryListsEveryModuleWithDocumentedDefaults) {
  const auto r = make_registry();
  for (const char* m : {"NullOutlierFilter", "RobustOutlierFilter", "MaxDistOutlierFilter", "MedianDistOutlierFilter",
                        "TrimmedDistOutlierFilter", "VarTrimmedDistOutlierFilter"}) {
    const ModuleSpec* spec = r.find(m);
    ASSERT_NE(spec, nullptr) << m;
    EXPECT_FALSE(spec->doc.empty());
    for (const auto& p : spec->params) EXPECT_FALSE(p.doc.empty()) << m << "." << p.name;
  }
  const auto defaults = [&](const char* m) { return r.find(m)->validate({}).values(); };
  const auto robust = defaults("RobustOutlierFilter");
  EXPECT_EQ(robust.at("robustFct"), "cauchy");
  EXPECT_EQ(robust.at("scaleEstimator"), "mad");
  EXPECT_EQ(robust.at("distanceType"), "point2point");
  EXPECT_EQ(std::stod(robust.at("tuning")), 1.0);
  EXPECT_EQ(std::stol(robust.at("nbIterationForScale")), 0);
  EXPECT_EQ(robust.at("approximation"), "inf");
  EXPECT_EQ(std::stod(defaults("TrimmedDistOutlierFilter").at("ratio")), 0.85);
  EXPECT_EQ(std::stod(defaults("MaxDistOutlierFilter").at("maxDist")), 1.0);
  EXPECT_EQ(std::stod(defaults("MedianDistOutlierFilter").at("factor")), 3.0);
  const auto var = defaults("VarTrimmedDistOutlierFilter");
  EXPECT_EQ(std::stod(var.at("minRatio")), 0.05);  // libpointmatcher's
  EXPECT_EQ(std::stod(var.at("maxRatio")), 0.99);
  EXPECT_EQ(std::stod(var.at("lambda")), 2.35);
}

TEST(Modules, BadParametersAreConfigErrorsNamingTheParameter) {
  struct Case {
    const char* module;
    std::map<std::string, std::string> params;
    std::vector<const char*> named;
  };
  const std::vector<Case> cases = {
      {"RobustOutlierFilter", {{"tuning", "0"}}, {"tuning"}},
      {"RobustOutlierFilter", {{"tuning", "-1"}}, {"tuning"}},
      {"RobustOutlierFilter", {{"tuning", "inf"}}, {"tuning"}},
      {"RobustOutlierFilter", {{"tuning", "abc"}}, {"tuning"}},
      {"RobustOutlierFilter", {{"robustFct", "Cauchy"}}, {"robustFct"}},  // case-sensitive, as libpointmatcher
      {"RobustOutlierFilter", {{"robustFct", "bisquare"}}, {"robustFct"}},
      {"RobustOutlierFilter", {{"scaleEstimator", "MAD"}}, {"scaleEstimator"}},
      {"RobustOutlierFilter", {{"nbIterationForScale", "-1"}}, {"nbIterationForScale"}},
      {"RobustOutlierFilter", {{"nbIterationForScale", "1.5"}}, {"nbIterationForScale"}},
      {"RobustOutlierFilter", {{"distanceType", "p2p"}}, {"distanceType"}},
      {"RobustOutlierFilter", {{"approximation", "-0.1"}}, {"approximation"}},
      {"RobustOutlierFilter", {{"scale", "1"}}, {"scale"}},  // unknown parameter
      {"TrimmedDistOutlierFilter", {{"ratio", "0"}}, {"ratio"}},
      {"TrimmedDistOutlierFilter", {{"ratio", "1.01"}}, {"ratio"}},
      {"TrimmedDistOutlierFilter", {{"ratio", "-0.5"}}, {"ratio"}},
      {"VarTrimmedDistOutlierFilter", {{"minRatio", "0"}}, {"minRatio"}},
      {"VarTrimmedDistOutlierFilter", {{"maxRatio", "1.5"}}, {"maxRatio"}},
      {"VarTrimmedDistOutlierFilter", {{"lambda", "inf"}}, {"lambda"}},
      {"VarTrimmedDistOutlierFilter", {{"minRatio", "0.8"}, {"maxRatio", "0.5"}}, {"minRatio", "maxRatio"}},
      {"MaxDistOutlierFilter", {{"maxDist", "0"}}, {"maxDist"}},
      {"MedianDistOutlierFilter", {{"factor", "0"}}, {"factor"}},
  };
  for (const auto& c : cases) {
    try {
      create(c.module, c.params);
      ADD_FAILURE() << c.module << ": no error for " << c.params.begin()->first << "=" << c.params.begin()->second;
    } catch (const ConfigError& e) {
      for (const char* name : c.named)
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(create("VarTrimmedDistOutlierFilter", {{"minRatio", "0.6"}, {"maxRatio", "0.6"}}));
  EXPECT_THROW(RobustOutlierFilter(RobustConfig{RobustFunction::Cauchy, 0.0}), ConfigError);
  EXPECT_THROW(TrimmedDistOutlierFilter(0.0), ConfigError);
}

TEST(Modules, SizeMismatchThrows) {
  const Eigen::ArrayXf d = random_errors(10, 1);
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(9);
  OutlierState s;
  for (const char* m : {"NullOutlierFilter", "RobustOutlierFilter", "TrimmedDistOutlierFilter"})
    EXPECT_THROW(create(m, {})->apply(d, s, w), Error) << m;
}

// Every configuration on degenerate inputs: no NaN, no inf, no negative weight; empty input is a no-op.
TEST(Modules, DegenerateInputsNeverGiveNanOrInf) {
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> configs = {
      {"NullOutlierFilter", {}},
      {"MaxDistOutlierFilter", {{"maxDist", "0.4"}}},
      {"MedianDistOutlierFilter", {}},
      {"TrimmedDistOutlierFilter", {{"ratio", "0.3"}}},
      {"VarTrimmedDistOutlierFilter", {}},
      {"VarTrimmedDistOutlierFilter", {{"minRatio", "0.05"}, {"maxRatio", "0.99"}, {"lambda", "40"}}}};
  for (const char* fct : {"cauchy", "welsch", "sc", "gm", "tukey", "huber", "L1", "L2", "student"})
    for (const char* scale : {"none", "mad", "berg", "std"})
      for (const char* k : {"1e-300", "1e-6", "1", "1e300"})
        configs.push_back({"RobustOutlierFilter", {{"robustFct", fct}, {"scaleEstimator", scale}, {"tuning", k}}});

  const float big = std::numeric_limits<float>::max(), inf = std::numeric_limits<float>::infinity();
  std::vector<Eigen::ArrayXf> inputs = {
      Eigen::ArrayXf(0),
      array({0}),
      Eigen::ArrayXf::Zero(100),
      array({0, 0, 0, 0, 0, 0, 1, 2, 3, 4}),  // MAD of squares = 0
      array({1e30f, big, 1e-30f, 0, 1, 1e20f, 1e-45f}),
      array({big, big, big}),
      array({inf, 1, 2, 3, 0}),
      array({inf, inf, inf, 1}),
      Eigen::ArrayXf::Constant(57, 0.25f),
  };
  for (const auto& [module, params] : configs) {
    const auto f = create(module, params);
    for (const auto& d : inputs) {
      OutlierState state;
      for (int it = 0; it < 3; ++it) {  // Berg's later iterations too
        state.iteration = it;
        Eigen::ArrayXf w = Eigen::ArrayXf::Ones(d.size());
        ASSERT_NO_THROW(f->apply(d, state, w));
        ASSERT_EQ(w.size(), d.size());
        for (Eigen::Index i = 0; i < w.size(); ++i) {
          ASSERT_TRUE(std::isfinite(w[i])) << module << " " << (params.empty() ? "" : params.begin()->second)
                                           << " k=" << (params.count("tuning") ? params.at("tuning") : "-")
                                           << " scale=" << (params.count("scaleEstimator") ? params.at("scaleEstimator") : "-")
                                           << " d=" << d[i] << " it=" << it;
          ASSERT_GE(w[i], 0.f);
          ASSERT_LE(w[i], kFloatMax);
        }
      }
    }
  }
}

TEST(Modules, AllZeroErrorsKeepEveryMatch) {
  const Eigen::ArrayXf d = Eigen::ArrayXf::Zero(50);
  for (const char* fct : {"cauchy", "welsch", "sc", "gm", "tukey", "huber"}) {
    const Eigen::ArrayXf w = weights_of(*create("RobustOutlierFilter", {{"robustFct", fct}}), d);  // mad: s = 0
    EXPECT_TRUE((w == 1).all()) << fct;
  }
  for (const char* m : {"TrimmedDistOutlierFilter", "VarTrimmedDistOutlierFilter", "MedianDistOutlierFilter"})
    EXPECT_TRUE((weights_of(*create(m, {}), d) == 1).all()) << m;
}

// ================================================================= the paper's 14 filters

TEST(PaperFilters, EveryNameMakesAValidModule) {
  // Table III's "All" parameter of each filter.
  const std::map<std::string, double> best = {
      {"L2", 0},          {"L1", 0},           {"Huber MAD", 0.33}, {"Cauchy", 0.20},     {"Cauchy MAD", 0.80},
      {"Cauchy Berg", 0.01}, {"SC MAD", 1.00}, {"GM MAD", 4.52},    {"Welsch MAD", 1.59}, {"Tukey MAD", 3.18},
      {"Student", 0.16},  {"Max. Dist.", 0.40}, {"Trim", 0.68},     {"Var. Trim.", 1.91}};
  ASSERT_EQ(paper_filter_names().size(), 14u);
  const Eigen::ArrayXf d = random_errors(1000, 17, 0, 1);
  for (const auto& name : paper_filter_names()) {
    ASSERT_TRUE(best.count(name)) << name;
    const PaperFilter pf = paper_filter(name, best.at(name));
    const auto f = create(pf.module, pf.params);
    EXPECT_EQ(f->name(), pf.module);
    if (!pf.parameter.empty()) {
      EXPECT_EQ(std::stod(pf.params.at(pf.parameter)), best.at(name)) << name;
    }
    const Eigen::ArrayXf w = weights_of(*f, d);
    EXPECT_TRUE(w.allFinite()) << name;
  }
  EXPECT_EQ(paper_filter("Cauchy", 0.1).params.at("tuning"), "0.1");
  EXPECT_EQ(paper_filter("Cauchy Berg", 0.01).params.at("scaleEstimator"), "berg");
  const PaperFilter berg = paper_filter("Cauchy Berg", 0.01);
  const auto berg_filter = create(berg.module, berg.params);
  const auto* robust = dynamic_cast<const RobustOutlierFilter*>(berg_filter.get());
  ASSERT_NE(robust, nullptr);
  EXPECT_DOUBLE_EQ(robust->k(), 4.304);
  EXPECT_EQ(paper_filter("Var. Trim.", 2.35).params.at("minRatio"), "0.4");
  EXPECT_EQ(paper_filter("L2", 0).module, "NullOutlierFilter");
  EXPECT_THROW(paper_filter("Cauchy Berg.", 1), ConfigError);
  EXPECT_THROW(paper_filter("cauchy", 1), ConfigError);
}

}  // namespace
}  // namespace robicp

// Radix selection and partial sorting equal nth_element and sort, with ties, zeros, +inf and negatives.
TEST(RadixSelect, EqualsNthElementAndSort) {
  robicp::Rng rng(31);
  std::vector<float> work, out;
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = 1 + static_cast<size_t>(rng.uniform(0, trial < 100 ? 50 : 5000));
    std::vector<float> v(n);
    for (float& x : v) {
      const double u = rng.uniform(0, 1);
      x = u < 0.1 ? 0.f : u < 0.15 ? std::numeric_limits<float>::infinity() : u < 0.3 ? 0.25f  // ties
          : u < 0.35 ? static_cast<float>(-rng.uniform(0, 10)) : static_cast<float>(rng.uniform(0, 1) * std::pow(10.0, rng.uniform(-6, 3)));
    }
    std::vector<float> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const size_t k = static_cast<size_t>(rng.uniform(0, static_cast<double>(n) - 1e-9));
    ASSERT_EQ(robicp::select_detail::kth_smallest(v.data(), n, k, work), sorted[k]) << "n " << n << " k " << k;
    const size_t m = 1 + static_cast<size_t>(rng.uniform(0, static_cast<double>(n) - 1e-9));
    robicp::select_detail::smallest_sorted(v.data(), n, m, out, work);
    ASSERT_EQ(out, std::vector<float>(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(m))) << "n " << n << " m " << m;
    // In place (the buffer holds the values), and all of them in one bucket (equal values).
    std::vector<float> in_place = v;
    ASSERT_EQ(robicp::select_detail::kth_smallest(in_place.data(), n, k, in_place), sorted[k]) << "in place, n " << n;
    std::vector<float> same(n, v[0]);
    ASSERT_EQ(robicp::select_detail::kth_smallest(same.data(), n, k, same), v[0]) << "equal values, n " << n;
  }
}

// mad_scale (SIMD square roots, radix medians) equals its definition evaluated with nth_element, to the bit.
TEST(RadixSelect, MadScaleEqualsItsDefinition) {
  robicp::Rng rng(32);
  std::vector<float> scratch;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Index n = 1 + static_cast<Eigen::Index>(rng.uniform(0, 3000));
    Eigen::ArrayXf d(n);
    for (Eigen::Index i = 0; i < n; ++i) d[i] = static_cast<float>(std::abs(rng.normal()) * 0.05 + rng.uniform(0, 1) * (i % 5 == 0));
    std::vector<float> v(d.data(), d.data() + n);
    const auto mid = v.begin() + n / 2;
    std::nth_element(v.begin(), mid, v.end());
    const double m2 = static_cast<double>(*mid) * *mid;
    for (Eigen::Index i = 0; i < n; ++i) v[static_cast<size_t>(i)] = static_cast<float>(std::sqrt(std::abs(static_cast<double>(d[i]) * d[i] - m2)));
    std::nth_element(v.begin(), mid, v.end());
    ASSERT_EQ(robicp::mad_scale(d, scratch), static_cast<double>(*mid)) << "n " << n;
  }
}
