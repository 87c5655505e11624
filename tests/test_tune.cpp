// robicp tune: budgets kept, resuming without repeating rows, the recommendations on a pair with gross
// outliers, the configs loading and registering, the report naming the winner.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/study/cluster/plan_file.hpp"
#include "robicp/study/results_db.hpp"
#include "robicp/tune/budget.hpp"
#include "robicp/tune/config_writer.hpp"
#include "robicp/tune/grid_refinement.hpp"
#include "robicp/tune/tune.hpp"
#include "robicp/util/transform_file.hpp"
#include "support/test_support.hpp"

using namespace robicp;
namespace fs = std::filesystem;

namespace {
tune::TuneOptions sim_options(const std::string& out, const std::string& budget) {
  tune::TuneOptions o;
  o.sources = {"sim:structured"};
  o.budget = tune::parse_budget(budget);
  o.out = test::fresh_path(out);
  o.small_scans = true;
  o.sim_scans = 10;
  o.progress = false;
  o.threads = 2;
  return o;
}

std::set<std::int64_t> ids(const std::string& db) {
  const auto v = study::ResultsDb(db, study::ResultsDb::Mode::ReadOnly).done_ids();
  return {v.begin(), v.end()};
}

std::string text_of(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A room scanned twice, the reading moved by `truth` and given a block of gross outliers outside the room.
struct OutlierPair {
  std::string source;
  PointCloud reference, reading;
  Eigen::Isometry3d truth;
};
OutlierPair outlier_pair(const std::string& name, Index extra) {
  OutlierPair p;
  p.reference = test::make_room(3000, 1);
  p.truth = test::random_transform(7, 0.3, 5);
  PointCloud room = test::make_room(3000, 2);
  room.transform(p.truth.inverse());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  const Index n = room.size();
  p.reading.points.resize(3, n + extra);
  p.reading.points.leftCols(n) = room.points;
  for (Index i = 0; i < extra; ++i) p.reading.points.col(n + i) = Eigen::Vector3f(6 + 3 * u(rng), 4 * u(rng), 3 * u(rng));
  const std::string dir = test::fresh_path(name);
  fs::create_directories(dir);
  write_cloud(dir + "/ref.csv", p.reference);
  write_cloud(dir + "/read.csv", p.reading);
  write_transform(dir + "/T.txt", p.truth);
  p.source = "pair:" + dir + "/ref.csv," + dir + "/read.csv," + dir + "/T.txt";
  return p;
}

// A tune of one small pair from starts 0.3 m / 10 deg off, on two threads, without a progress bar.
tune::TuneOptions pair_tune(const std::string& source, const std::string& budget, const std::string& out) {
  tune::TuneOptions o;
  o.sources = {source};
  o.budget = tune::parse_budget(budget);
  o.out = test::fresh_path(out);
  o.max_translation = 0.3, o.max_angle_deg = 10;
  o.progress = false;
  o.threads = 2;
  return o;
}
}  // namespace

TEST(TuneBudget, ParsesTimesAndCounts) {
  EXPECT_DOUBLE_EQ(tune::parse_budget("10m").seconds, 600);
  EXPECT_DOUBLE_EQ(tune::parse_budget("90s").seconds, 90);
  EXPECT_DOUBLE_EQ(tune::parse_budget("1h").seconds, 3600);
  EXPECT_FALSE(tune::parse_budget("2000").is_time);
  EXPECT_EQ(tune::parse_budget("2000").registrations, 2000);
  EXPECT_THROW(tune::parse_budget("10x"), Error);
  EXPECT_THROW(tune::parse_budget("1.5"), Error);
}

TEST(TuneGrid, CoarseGridHasOneValuePerDecade) {
  const auto g = tune::coarse_grid();
  EXPECT_EQ(g.size(), 9u * 9 + 3 * 5 + 2);
}

TEST(TuneGrid, ExplicitConfigurationsKeptInThePlanTextAndFile) {
  study::PlanOptions o;
  o.sources = {"sim:structured"};
  o.configs = {{"L1", std::nan("")}, {"Trim", 0.25}};
  const study::Plan plan(o);
  EXPECT_EQ(plan.configs().size(), 2u);
  EXPECT_NE(plan.to_text().find("configs: [L1 nan] [Trim 0.25]"), std::string::npos) << plan.to_text();
  const study::PlanFile back = study::parse_plan_yaml(study::plan_yaml({o, 1}), "<plan>");
  EXPECT_EQ(study::Plan(back.options).to_text(), plan.to_text());
  study::PlanOptions plain;  // without configs: the text of before
  EXPECT_EQ(study::Plan(plain).to_text().find("configs:"), std::string::npos);
}

TEST(TuneGrid, AddedStartsContinueTheStartsOfBefore) {
  study::PlanOptions o;
  o.sources = {"sim:structured"};
  o.configs = {{"L1", std::nan("")}};
  o.perturbations = 3;
  study::PlanOptions more = o;
  more.first_perturbation = 2, more.perturbations = 1;
  const study::StudyPair pair;
  EXPECT_TRUE(study::Plan(more).initial(pair, 0, 0).isApprox(study::Plan(o).initial(pair, 0, 2)));
  EXPECT_NE(study::Plan(more).to_text().find("first_perturbation: 2"), std::string::npos);
}

TEST(TuneConfig, OutlierBlockReplacedAndLoads) {
  const std::string yaml = tune::config_with_filter(default_config_yaml(), "Trim", 0.7);
  EXPECT_NE(yaml.find("TrimmedDistOutlierFilter: {ratio: 0.7}"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("RobustOutlierFilter"), std::string::npos);
  EXPECT_EQ(parse_pipeline(yaml).outlier_filters.size(), 1u);
  EXPECT_NO_THROW(parse_pipeline(tune::config_with_filter(default_config_yaml(), "L2", std::nan(""))));
}

TEST(Tune, CountBudgetKept) {
  const tune::TuneOptions o = sim_options("tune-count", "600");
  const tune::TuneResult r = tune::run_tune(o, std::cerr);
  EXPECT_TRUE(r.complete);
  EXPECT_LE(r.rows, 600);
  EXPECT_GE(r.rows, 450);
  EXPECT_EQ(r.ran, r.rows);
}

TEST(Tune, TimeBudgetKept) {
  const tune::TuneOptions o = sim_options("tune-time", "20s");
  const tune::TuneResult r = tune::run_tune(o, std::cerr);
  EXPECT_GT(r.rows, 0);
  EXPECT_GE(r.seconds, 18.0);
  EXPECT_LE(r.seconds, 22.0);
}

TEST(Tune, InterruptedTuneResumesWithoutRepeatingRows) {
  tune::TuneOptions o = sim_options("tune-resume", "600");
  o.max_jobs = 250;  // stops inside the refined stage's predecessor or the stage itself
  const tune::TuneResult first = tune::run_tune(o, std::cerr);
  EXPECT_FALSE(first.complete);
  EXPECT_EQ(first.ran, 250);
  const auto coarse_before = ids(o.out + "/coarse.db");
  o.max_jobs = -1;
  const tune::TuneResult second = tune::run_tune(o, std::cerr);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(first.ran + second.ran, second.rows);
  const auto coarse_after = ids(o.out + "/coarse.db");
  for (auto id : coarse_before) EXPECT_TRUE(coarse_after.count(id));
  EXPECT_EQ(tune::run_tune(o, std::cerr).ran, 0);
}

TEST(Tune, GrossOutliersNeverRecommendL2AndConfigsRegister) {
  const OutlierPair p = outlier_pair("tune-outlier-pair", 2500);
  const tune::TuneOptions o = pair_tune(p.source, "700", "tune-outliers");
  const tune::TuneResult r = tune::run_tune(o, std::cerr);
  ASSERT_TRUE(r.complete);
  EXPECT_NE(r.ranking.best.filter, "L2");
  EXPECT_NE(r.ranking.robust.filter, "L2");
  double l2 = 0;
  for (const auto& f : r.ranking.filters)
    if (f.filter == "L2") l2 = f.median_dt;
  EXPECT_GT(l2, 3 * r.ranking.best.median_dt);  // L2 is pulled by the outliers
  for (const char* name : {"best.yaml", "robust.yaml"}) {
    const Icp icp(load_pipeline(o.out + "/" + name));
    const Result res = icp(p.reading, p.reference, Eigen::Isometry3d::Identity());
    EXPECT_LT(translation_error(p.truth, res.transform), 0.05) << name;
  }
  const std::string report = text_of(o.out + "/report.md");
  EXPECT_NE(report.find(r.ranking.best.filter), std::string::npos);
  EXPECT_NE(report.find("ground truth"), std::string::npos);
}

TEST(Tune, PairWithoutTransformScoredAgainstConsensus) {
  const OutlierPair p = outlier_pair("tune-clean-pair", 0);
  // pair:REF,READ
  const tune::TuneOptions o = pair_tune(p.source.substr(0, p.source.rfind(',')), "300", "tune-consensus");
  const tune::TuneResult r = tune::run_tune(o, std::cerr);
  ASSERT_EQ(r.references.size(), 1u);
  EXPECT_TRUE(r.references[0].consensus);
  EXPECT_GT(r.references[0].total, 0);
  EXPECT_LT(translation_error(p.truth, read_transform(o.out + "/consensus-0.txt")), 0.05);
  const std::string meta = study::ResultsDb(o.out + "/coarse.db", study::ResultsDb::Mode::ReadOnly).meta("reference");
  EXPECT_NE(meta.find("consensus"), std::string::npos) << meta;
  const std::string report = text_of(o.out + "/report.md");
  EXPECT_NE(report.find("consensus:"), std::string::npos);
  EXPECT_LT(r.ranking.best.median_dt, 0.05);
}
