// The study on a cluster: plan files, shards of whole pairs, merges that refuse partial or duplicated
// results, and the sbatch script.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "robicp/error.hpp"
#include "robicp/study/cluster/plan_file.hpp"
#include "robicp/study/cluster/shards.hpp"
#include "robicp/study/cluster/slurm.hpp"
#include "robicp/study/results_db.hpp"
#include "robicp/study/runner.hpp"
#include "support/test_support.hpp"

using namespace robicp::study;
using robicp::test::fresh_path;

namespace {

// One small environment, 3 pairs, 2 configurations, 2 perturbations: 12 jobs in 3 shards.
PlanFile small_plan() {
  PlanFile p;
  p.options = preset("smoke");
  p.options.sources = {"sim:structured"};
  p.options.pairs = 3;
  p.options.filters = {"L2", "Max. Dist."};
  p.options.grid = GridSize{1, 1, 1};
  p.options.perturbations = 2;
  p.shards = 3;
  return p;
}

// Runs shard s of the plan file into its default database.
void run_shard(const std::string& plan_path, const PlanFile& pf, int s) {
  RunOptions r;
  r.shard = s;
  r.shards = pf.shards;
  r.database = shard_db_path(plan_path, s);
  r.progress = false;
  r.threads = 2;
  run_study(Plan(pf.options), r);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(PlanFile, RoundTripsEveryOption) {
  PlanFile p = small_plan();
  p.options.sources = {"sim:structured", "derived:/data/a b.vtk"};
  p.options.filters = {"Cauchy MAD", "Var. Trim."};
  p.options.config = "/etc/robicp/pipeline with space.yaml";
  p.options.max_angle_deg = 12.5;
  p.options.seed = 18446744073709551557ull;
  const std::string path = fresh_path("plan.yaml");
  write_plan_file(path, p);
  const PlanFile q = read_plan_file(path);
  EXPECT_EQ(Plan(q.options).to_text(), Plan(p.options).to_text());
  EXPECT_EQ(q.shards, 3);
}

TEST(PlanFile, ErrorsNameFileLineAndKey) {
  const std::string text = plan_yaml(small_plan());
  auto expect_error = [](const std::string& yaml, const std::string& part) {
    try {
      parse_plan_yaml(yaml, "p.yaml");
      ADD_FAILURE() << "no error for: " << part;
    } catch (const robicp::FileError& e) {
      EXPECT_TRUE(contains(e.what(), "p.yaml")) << e.what();
      EXPECT_TRUE(contains(e.what(), part)) << e.what();
    }
  };
  expect_error(text.substr(0, text.find("pairs:")) + text.substr(text.find("min_overlap")), "missing key 'pairs'");
  std::string bad = text;
  bad.replace(bad.find("perturbations: 2"), 16, "perturbations: many");
  expect_error(bad, "bad value for 'perturbations'");
  std::string too_many = text;
  too_many.replace(too_many.find("shards: 3"), 9, "shards: 9");
  expect_error(too_many, "shards must be in [1, 3]");
  expect_error("robicp_plan: [1, 2\n", "YAML syntax");
}

TEST(Shards, WholePairsInBalancedContiguousBlocks) {
  std::vector<int> seen;
  for (int s = 0; s < 4; ++s) {
    const auto pairs = shard_pairs(10, 4, s);
    EXPECT_GE(pairs.size(), 2u);
    EXPECT_LE(pairs.size(), 3u);
    for (int p : pairs) {
      seen.push_back(p);
      EXPECT_EQ(shard_of_pair(10, 4, p), s);
    }
  }
  for (int p = 0; p < 10; ++p) EXPECT_EQ(seen[static_cast<size_t>(p)], p);
  EXPECT_THROW(shard_pairs(3, 4, 0), robicp::Error);
  EXPECT_THROW(shard_pairs(3, 3, 3), robicp::Error);
  EXPECT_EQ(shard_db_path("/x/run.yaml", 7), "/x/run.shard-7.db");
}

TEST(Shards, MergeEqualsOneRunAndRefusesMissingOrDuplicatedJobs) {
  const PlanFile pf = small_plan();
  const std::string plan_path = fresh_path("cluster.yaml");
  write_plan_file(plan_path, pf);
  for (int s = 0; s < 3; ++s) std::filesystem::remove(shard_db_path(plan_path, s));
  run_shard(plan_path, pf, 0);
  run_shard(plan_path, pf, 2);
  const auto status = shard_status(plan_path);
  EXPECT_TRUE(status[0].complete() && status[2].complete());
  EXPECT_FALSE(status[1].exists);

  const std::string merged = fresh_path("merged.db");
  try {
    merge_shards({shard_db_path(plan_path, 0), shard_db_path(plan_path, 2)}, merged);
    ADD_FAILURE() << "merged without shard 1";
  } catch (const robicp::Error& e) {
    EXPECT_TRUE(contains(e.what(), "shard 1 of 3 (pair 1): 0 of 4 jobs; no database given for it")) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(merged)) << "a refused merge writes nothing";
  MergeOptions partial;
  partial.allow_partial = true;
  EXPECT_EQ(merge_shards({shard_db_path(plan_path, 0), shard_db_path(plan_path, 2)}, fresh_path("partial.db"), partial).rows, 8);
  EXPECT_THROW(merge_shards({shard_db_path(plan_path, 0), shard_db_path(plan_path, 0)}, fresh_path("dup.db")), robicp::Error);

  run_shard(plan_path, pf, 1);
  const MergeSummary sum = merge_shards({shard_db_path(plan_path, 0), shard_db_path(plan_path, 1), shard_db_path(plan_path, 2)}, merged);
  EXPECT_EQ(sum.rows, 12);
  EXPECT_TRUE(sum.missing.empty());

  RunOptions one;
  one.database = fresh_path("one.db");
  one.progress = false;
  run_study(Plan(pf.options), one);
  const auto a = ResultsDb(merged, ResultsDb::Mode::ReadOnly).rows(), b = ResultsDb(one.database, ResultsDb::Mode::ReadOnly).rows();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].job_id, b[i].job_id);
    EXPECT_TRUE(a[i].final_.matrix() == b[i].final_.matrix()) << "job " << a[i].job_id;
  }
  EXPECT_THROW(merge_shards({shard_db_path(plan_path, 0)}, merged, partial), robicp::Error) << "output already holds rows";
}

TEST(Shards, AShardDatabaseRefusesAnotherShard) {
  const PlanFile pf = small_plan();
  const std::string plan_path = fresh_path("wrong.yaml");
  write_plan_file(plan_path, pf);
  std::filesystem::remove(shard_db_path(plan_path, 0));
  run_shard(plan_path, pf, 0);
  RunOptions r;
  r.shard = 1;
  r.shards = 3;
  r.database = shard_db_path(plan_path, 0);
  r.progress = false;
  EXPECT_THROW(run_study(Plan(pf.options), r), robicp::Error);
}

TEST(Slurm, ArraySpecAndScript) {
  EXPECT_EQ(array_spec({3, 0, 1, 2}), "0-3");
  EXPECT_EQ(array_spec({1, 4, 5, 6, 9}), "1,4-6,9");
  SlurmOptions o;
  o.executable = "/opt/robicp/bin/robicp";
  o.partition = "cpu";
  o.time = "02:00:00";
  o.account = "def-lab";
  o.cpus_per_task = 8;
  const std::string s = sbatch_script("/data/run.yaml", {0, 1, 2, 3}, o);
  EXPECT_TRUE(contains(s, "#SBATCH --array=0-3\n"));
  EXPECT_TRUE(contains(s, "#SBATCH --cpus-per-task=8\n"));
  EXPECT_TRUE(contains(s, "#SBATCH --partition=cpu\n"));
  EXPECT_TRUE(contains(s, "#SBATCH --time=02:00:00\n"));
  EXPECT_TRUE(contains(s, "#SBATCH --account=def-lab\n"));
  EXPECT_FALSE(contains(s, "--mem"));
  EXPECT_TRUE(contains(s, "'/opt/robicp/bin/robicp' study run --plan '/data/run.yaml' --shard \"$SLURM_ARRAY_TASK_ID\""));
  EXPECT_THROW(sbatch_script("/data/run.yaml", {}, o), robicp::Error);
}
