// The study: the paper's plan size, stable job ids, and resumable, thread-independent results.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "robicp/error.hpp"
#include "robicp/study/plan.hpp"
#include "robicp/study/results_db.hpp"
#include "robicp/study/runner.hpp"
#include "support/test_support.hpp"

using namespace robicp::study;
using robicp::test::fresh_path;

namespace {
// A tiny plan: one small simulated environment, two pairs, a few filters.
PlanOptions tiny() {
  PlanOptions o = preset("smoke");
  o.sources = {"sim:structured"};
  o.filters = {"L2", "Cauchy MAD", "Var. Trim."};
  o.grid = GridSize{1, 1, 2};
  o.perturbations = 2;
  return o;
}


RunOptions quiet(const std::string& db, int threads) {
  RunOptions r;
  r.database = db;
  r.threads = threads;
  r.progress = false;
  return r;
}

void expect_same_rows(const std::vector<Row>& a, const std::vector<Row>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].job_id, b[i].job_id);
    EXPECT_TRUE(a[i].final_.matrix() == b[i].final_.matrix()) << "job " << a[i].job_id;
    EXPECT_TRUE(a[i].initial.matrix() == b[i].initial.matrix()) << "job " << a[i].job_id;
    EXPECT_EQ(a[i].iterations, b[i].iterations);
  }
}
}  // namespace

TEST(StudyPlan, PaperSizeIs2359296) {
  const Plan plan(preset("paper"));
  EXPECT_EQ(plan.configs().size(), 512u);
  EXPECT_EQ(plan.size(), 2359296);
}

TEST(StudyPlan, GridsFollowThePaper) {
  const auto configs = paper_grid();
  int cauchy = 0, trim = 0;
  double kmin = 1e9, kmax = 0;
  for (const auto& c : configs) {
    if (c.filter == "Cauchy") {
      ++cauchy;
      kmin = std::min(kmin, c.parameter);
      kmax = std::max(kmax, c.parameter);
    }
    trim += c.filter == "Trim";
  }
  EXPECT_EQ(cauchy, 50);
  EXPECT_EQ(trim, 20);
  EXPECT_DOUBLE_EQ(kmin, 1e-6);
  EXPECT_NEAR(kmax, 100, 1e-9);
  const auto z1 = log_grid(1e-6, 0.1, 20, false);
  EXPECT_LT(z1.back(), 0.1);  // Z1 = [1e-6, 0.1[
  EXPECT_NEAR(std::log10(z1[1]) - std::log10(z1[0]), 0.25, 1e-12);
}

// Presets: sources x pairs x configurations x perturbations, configurations from the grid sizes
// (L1, L2; 9 M-estimators/Student on the two log grids; Max. Dist., Trim, Var. Trim. on the linear one).
TEST(StudyPlan, PresetSizes) {
  struct Expected {
    const char* name;
    int sources, pairs, perturbations, configs;
  };
  for (const Expected& e : {Expected{"smoke", 3, 2, 32, 2 + 9 * (1 + 2) + 3 * 2},
                            Expected{"quick", 3, 4, 8, 2 + 9 * (2 + 8) + 3 * 6},
                            Expected{"paper", 3, 12, 128, 2 + 9 * (20 + 30) + 3 * 20}}) {
    const Plan plan(preset(e.name));
    EXPECT_EQ(static_cast<int>(plan.options().sources.size()), e.sources) << e.name;
    EXPECT_EQ(plan.options().pairs, e.pairs) << e.name;
    EXPECT_EQ(plan.options().perturbations, e.perturbations) << e.name;
    EXPECT_EQ(static_cast<int>(plan.configs().size()), e.configs) << e.name;
    EXPECT_EQ(plan.size(), static_cast<std::int64_t>(e.sources) * e.pairs * e.configs * e.perturbations) << e.name;
    std::set<std::string> filters;
    for (const auto& c : plan.configs()) filters.insert(c.filter);
    EXPECT_EQ(filters.size(), 14u) << e.name << ": every filter of Table III";
  }
  EXPECT_EQ(Plan(preset("smoke")).size(), 6720);
  EXPECT_EQ(Plan(preset("quick")).size(), 10560);
}

// The paper's perturbation on 10 000 draws: translation uniform in the 1 m ball, angle uniform in
// [0, 25] deg, axis uniform on the sphere.
TEST(StudyPlan, PerturbationStatisticsOn10000Draws) {
  const Plan plan(preset("quick"));
  StudyPair pair;  // identity truth: the initial transform is the perturbation
  const int n = 10000;
  int inner = 0;
  double angle_sum = 0, max_t = 0, max_angle = 0;
  Eigen::Vector3d axis_mean = Eigen::Vector3d::Zero(), axis_sq = Eigen::Vector3d::Zero(), t_mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d T = plan.initial(pair, i / 128, i % 128);
    const double t = T.translation().norm();
    const Eigen::AngleAxisd aa(T.linear());
    max_t = std::max(max_t, t);
    max_angle = std::max(max_angle, aa.angle());
    inner += t <= 0.5;
    angle_sum += aa.angle();
    axis_mean += aa.axis();
    axis_sq += aa.axis().cwiseAbs2();
    t_mean += T.translation();
  }
  EXPECT_LE(max_t, 1.0);
  EXPECT_GT(max_t, 0.99);
  EXPECT_LE(max_angle, 25 * M_PI / 180 + 1e-12);
  EXPECT_GT(max_angle, 24.9 * M_PI / 180);
  // Uniform in the ball: P(|t| <= r) = r^3, so 1/8 inside half the radius (binomial sd 0.0033).
  EXPECT_NEAR(inner / double(n), 0.125, 0.015);
  EXPECT_NEAR(angle_sum / n * 180 / M_PI, 12.5, 0.3);  // sd of the mean 0.072 deg
  EXPECT_LT((axis_mean / n).norm(), 0.04);                // isotropic axis: zero mean ...
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(axis_sq[r] / n, 1.0 / 3, 0.02);  // ... equal second moments
  EXPECT_LT((t_mean / n).norm(), 0.03);
}

TEST(StudyPlan, JobIdsRoundTripAndGroupPairs) {
  const Plan plan(preset("quick"));
  for (std::int64_t id : {0ll, 1ll, 777ll, static_cast<long long>(plan.size() - 1)}) {
    const JobKey k = plan.job(id);
    EXPECT_EQ(plan.job_id(k), id);
  }
  EXPECT_EQ(plan.job(plan.jobs_per_pair()).pair, 1);
  EXPECT_EQ(plan.job(plan.jobs_per_pair() - 1).pair, 0);
}

TEST(StudyPlan, PerturbationsAreThePapersAndSharedAcrossFilters) {
  const Plan plan(preset("quick"));
  StudyPair pair;  // identity truth
  double max_t = 0, max_r = 0;
  for (int p = 0; p < 64; ++p) {
    const auto T = plan.initial(pair, 3, p);
    max_t = std::max(max_t, T.translation().norm());
    max_r = std::max(max_r, Eigen::AngleAxisd(T.linear()).angle());
  }
  EXPECT_LE(max_t, 1.0);
  EXPECT_GT(max_t, 0.7);
  EXPECT_LE(max_r, 25 * M_PI / 180 + 1e-12);
  EXPECT_TRUE(plan.initial(pair, 3, 5).matrix() == plan.initial(pair, 3, 5).matrix());
  EXPECT_FALSE(plan.initial(pair, 3, 5).matrix() == plan.initial(pair, 4, 5).matrix());
}

TEST(StudyRun, ResumedRunEqualsUninterruptedAndThreadCountDoesNotMatter) {
  const Plan plan(tiny());
  const std::string full = fresh_path("full.db");
  const RunSummary s = run_study(plan, quiet(full, 2));
  EXPECT_EQ(s.ran, plan.size());

  // Interrupted after a few jobs, then resumed, on one thread.
  const std::string resumed = fresh_path("resumed.db");
  RunOptions first = quiet(resumed, 1);
  first.max_jobs = 5;
  EXPECT_EQ(run_study(plan, first).ran, 5);
  const RunSummary rest = run_study(plan, quiet(resumed, 1));
  EXPECT_EQ(rest.already, 5);
  EXPECT_EQ(rest.ran, plan.size() - 5);
  expect_same_rows(ResultsDb(full).rows(), ResultsDb(resumed).rows());

  // Nothing left to do: a third run adds nothing.
  EXPECT_EQ(run_study(plan, quiet(resumed, 2)).ran, 0);
}

TEST(StudyRun, RowsHoldTheProtocolsErrors) {
  const Plan plan(tiny());
  const std::string db = fresh_path("rows.db");
  run_study(plan, quiet(db, 2));
  for (const Row& r : ResultsDb(db).rows()) {
    EXPECT_GE(r.overlap, 0.0);
    EXPECT_LE(r.overlap, 1.0);
    EXPECT_TRUE(std::isfinite(r.dt));
    EXPECT_GE(r.dtheta, 0.0);
    EXPECT_LE(r.iterations, 40);
    EXPECT_EQ(r.filter, plan.configs()[static_cast<size_t>(plan.job(r.job_id).config)].filter);
  }
}

TEST(StudyRun, AnotherPlanIsRefused) {
  const std::string db = fresh_path("other.db");
  RunOptions o = quiet(db, 1);
  o.max_jobs = 1;
  run_study(Plan(tiny()), o);
  PlanOptions other = tiny();
  other.seed = 99;
  EXPECT_THROW(run_study(Plan(other), o), robicp::Error);
}

TEST(StudyRun, UnwritableDatabaseIsAClearError) {
  try {
    run_study(Plan(tiny()), quiet("/nonexistent-dir/results.db", 1));
    FAIL();
  } catch (const robicp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/results.db"), std::string::npos) << e.what();
  }
}
