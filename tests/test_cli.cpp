// The command line tool, run as a user would.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "robicp/datasets/kitti_sequence.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/util/transform_file.hpp"
#include "support/test_support.hpp"

using namespace robicp;

namespace {
struct CliRun {
  int status;
  std::string out;
};
CliRun run(const std::string& args) {
  const std::string cmd = std::string(ROBICP_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int rc = p ? pclose(p) : -1;
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(Cli, HelpEverywhere) {
  for (const char* sub : {"", "register ", "list ", "demo ", "map ", "map-eval ", "export-kitti "}) {
    const CliRun r = run(std::string(sub) + "--help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_TRUE(contains(r.out, "Usage")) << r.out;
  }
}

TEST(Cli, ListShowsEveryStageWithDefaults) {
  const CliRun r = run("list");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* m : {"SurfaceNormalDataPointsFilter", "MaxDensityDataPointsFilter", "KDTreeMatcher",
                        "RobustOutlierFilter", "VarTrimmedDistOutlierFilter", "PointToPlaneErrorMinimizer",
                        "DifferentialTransformationChecker", "robustFct", "default"})
    EXPECT_TRUE(contains(r.out, m)) << m;
}

TEST(Cli, RegisterRealScansWritesTransform) {
  const std::string out = test::temp_dir() + "/T.txt", aligned = test::temp_dir() + "/aligned.ply";
  const CliRun r = run("register --reference " + test::data_path("libpointmatcher/indoor-cloud_0.vtk") + " --reading " +
                    test::data_path("libpointmatcher/indoor-cloud_1.vtk") + " --output " + out + " --aligned " + aligned);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "converged")) << r.out;
  EXPECT_TRUE(contains(r.out, "matching")) << r.out;
  const Eigen::Isometry3d T = read_transform(out);
  // The indoor pair moves by about 0.6 m and 6.6 degrees (shared/data README).
  EXPECT_NEAR(T.translation().norm(), 0.6, 0.25);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle() * 180 / M_PI, 6.6, 2.0);
  EXPECT_TRUE(std::ifstream(aligned).good());
}

TEST(Cli, BrokenConfigNamesTheProblem) {
  const std::string cfg = test::temp_dir() + "/bad.yaml";
  std::ofstream(cfg) << "outlierFilters:\n  - TrimmedDistOutlierFilter: {ratio: 2}\nerrorMinimizer: PointToPointErrorMinimizer\n";
  const CliRun r = run("register --reference " + test::data_path("libpointmatcher/indoor-cloud_0.vtk") + " --reading " +
                    test::data_path("libpointmatcher/indoor-cloud_1.vtk") + " --config " + cfg);
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(contains(r.out, "bad.yaml:2")) << r.out;
  EXPECT_TRUE(contains(r.out, "ratio")) << r.out;
}

TEST(Cli, MissingFileIsRejected) {
  const CliRun r = run("register --reference /nonexistent.ply --reading /nonexistent.ply");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(contains(r.out, "nonexistent")) << r.out;
}

namespace {
// The translation error (mm) of each filter row of `robicp demo`'s table, by filter name.
std::map<std::string, double> demo_errors(const std::string& out) {
  std::map<std::string, double> errors;
  std::istringstream lines(out);
  const std::vector<std::string>& names = paper_filter_names();
  for (std::string line; std::getline(lines, line);) {
    std::string name = line.substr(0, 12);  // the filter column
    name.erase(name.find_last_not_of(' ') + 1);
    if (std::find(names.begin(), names.end(), name) == names.end()) continue;
    std::istringstream row(line.substr(12));
    std::string parameter;
    double mm = -1;
    row >> parameter >> mm;
    errors[name] = mm;
  }
  return errors;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
}  // namespace

TEST(Cli, DemoRegistersWithTheFourteenFiltersAndDrawsAPng) {
  const std::string dir = test::temp_dir() + "/demo-out";
  const CliRun r = run("demo --out " + dir);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::map<std::string, double> errors = demo_errors(r.out);
  ASSERT_EQ(errors.size(), 14u) << r.out;
  std::vector<double> robust;
  for (const auto& [name, mm] : errors)
    if (name != "L2") robust.push_back(mm);
  EXPECT_LT(median(robust), errors.at("L2")) << r.out;
  EXPECT_LT(errors.at("Var. Trim."), 50) << r.out;  // 5 cm, from a start 0.5 m and 4.5 degrees off
  EXPECT_LT(errors.at("Cauchy MAD"), 50) << r.out;
  EXPECT_TRUE(contains(r.out, "best: ")) << r.out;
  EXPECT_TRUE(contains(r.out, "picture: " + dir + "/demo.png")) << r.out;
  std::ifstream png(dir + "/demo.png", std::ios::binary);
  std::string magic(8, '\0');
  png.read(magic.data(), 8);
  EXPECT_EQ(magic, std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(Cli, DemoWithoutGnuplotStillPrintsTheTable) {
  const std::string dir = test::temp_dir() + "/demo-no-gnuplot";
  const CliRun r = run("demo --environment unstructured --gnuplot /nonexistent/gnuplot --out " + dir);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(demo_errors(r.out).size(), 14u) << r.out;
  EXPECT_TRUE(contains(r.out, "picture skipped: gnuplot ('/nonexistent/gnuplot') cannot be run")) << r.out;
  EXPECT_FALSE(std::ifstream(dir + "/demo.png").good());
}

TEST(Cli, DemoUnknownEnvironmentIsAClearError) {
  const CliRun r = run("demo --environment moon");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(contains(r.out, "moon not in {structured,semi-structured,unstructured}")) << r.out;
}

TEST(Cli, TuneHelpAndBadSource) {
  const CliRun help = run("tune --help");
  EXPECT_EQ(help.status, 0);
  for (const char* part : {"--budget", "--filter", "--config", "--out", "--threads", "--perturbation", "pair:REF,READ"})
    EXPECT_TRUE(contains(help.out, part)) << part << "\n" << help.out;
  const std::string out = test::temp_dir() + "/tune-bad";
  const CliRun bad = run("tune nope:x --budget 100 --no-progress --out " + out);
  EXPECT_NE(bad.status, 0);
  EXPECT_TRUE(contains(bad.out, "unknown source 'nope:x'")) << bad.out;
  const CliRun pair = run("tune pair:only-one --budget 100 --no-progress --out " + out + "-2");
  EXPECT_NE(pair.status, 0);
  EXPECT_TRUE(contains(pair.out, "pair:REF,READ")) << pair.out;
}

TEST(Cli, ExportKittiWritesAFolderAndNamesBadSequences) {
  const std::string dir = test::temp_dir() + "/export_kitti";
  const CliRun r = run("export-kitti sim:structured --scans 2 --no-progress --out " + dir);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "wrote 2 scans")) << r.out;
  const study::KittiSequence seq(dir);
  EXPECT_EQ(seq.size(), 2);
  const CliRun bad = run("export-kitti sim:nowhere --out " + dir);
  EXPECT_EQ(bad.status, 1);
  EXPECT_TRUE(contains(bad.out, "sim:semi-structured")) << bad.out;
}
