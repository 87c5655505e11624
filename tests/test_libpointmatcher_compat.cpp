// What makes robicp a drop-in for libpointmatcher beyond the modules: the inspector: and logger: sections, the
// per-iteration reading filters it refuses, and README's module table, which must be `robicp list --markdown`.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "robicp/pipeline/config.hpp"
#include "support/test_support.hpp"

using namespace robicp;

namespace {
const std::string kModules = R"(
errorMinimizer: PointToPointErrorMinimizer
transformationCheckers: [CounterTransformationChecker]
)";

std::string config_error(const std::string& yaml) {
  try {
    parse_pipeline(yaml, "lpm.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  size_t n = 0;
  while (pipe && (n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  return out;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(LibpointmatcherCompat, NullInspectorAndNullLoggerAreNoOps) {
  const Pipeline p = parse_pipeline(kModules + "inspector:\n  NullInspector\nlogger:\n  NullLogger\n");
  EXPECT_EQ(p.inspection.module, "NullInspector");
  EXPECT_TRUE(p.inspection.stats_file.empty());
  EXPECT_FALSE(p.inspection.times_to_stderr);
  EXPECT_EQ(p.logging.module, "NullLogger");
  EXPECT_TRUE(p.logging.info_file.empty() && p.logging.warning_file.empty());
}

TEST(LibpointmatcherCompat, InspectorsAndLoggersTakeLibpointmatchersParameters) {
  const Pipeline p = parse_pipeline(kModules + R"(
inspector:
  PerformanceInspector: {baseFileName: run, dumpPerfOnExit: 1}
logger:
  FileLogger: {infoFileName: info.log, warningFileName: warn.log, displayLocation: 1}
)");
  EXPECT_EQ(p.inspection.stats_file, "run-times.csv");
  EXPECT_TRUE(p.inspection.times_to_stderr);
  EXPECT_EQ(p.logging.info_file, "info.log");
  EXPECT_EQ(p.logging.warning_file, "warn.log");
  const Pipeline v = parse_pipeline(kModules + "inspector:\n  VTKFileInspector: {baseFileName: out, dumpReading: 1, precision: 9}\n");
  EXPECT_TRUE(v.inspection.dumps_iterations);
  EXPECT_TRUE(v.inspection.stats_file.empty());  // its baseFileName names VTK files
}

TEST(LibpointmatcherCompat, UnknownInspectorOrLoggerIsRefusedLikeAModule) {
  const std::string e = config_error(kModules + "inspector:\n  ROSInspector\n");
  EXPECT_TRUE(contains(e, "lpm.yaml:5:")) << e;
  EXPECT_TRUE(contains(e, "unknown inspector 'ROSInspector'")) << e;
  EXPECT_TRUE(contains(e, "NullInspector, PerformanceInspector, VTKFileInspector")) << e;
  const std::string l = config_error(kModules + "logger:\n  FileLogger: {infoFile: a.log}\n");
  EXPECT_TRUE(contains(l, "lpm.yaml:5:")) << l;
  EXPECT_TRUE(contains(l, "unknown parameter 'infoFile'")) << l;
  EXPECT_TRUE(contains(l, "infoFileName")) << l;
}

TEST(LibpointmatcherCompat, PerIterationReadingFiltersAreRefusedUnlessEmpty) {
  EXPECT_EQ(config_error(kModules + "readingStepDataPointsFilters: []\n"), "");
  EXPECT_EQ(config_error(kModules + "readingStepDataPointsFilters:\n"), "");
  const std::string e = config_error(kModules + "readingStepDataPointsFilters:\n  - RandomSamplingDataPointsFilter: {prob: 0.5}\n");
  EXPECT_TRUE(contains(e, "lpm.yaml:5:")) << e;
  EXPECT_TRUE(contains(e, "readingDataPointsFilters")) << e;  // where to move them
}

// The FileLogger's info file gets register's report; the PerformanceInspector's CSV its stage times.
TEST(LibpointmatcherCompat, RegisterWritesTheLogAndTheTimes) {
  const std::string dir = test::temp_dir();
  const std::string config = dir + "/log.yaml";
  std::ofstream(config) << "readingDataPointsFilters:\n  - RandomSamplingDataPointsFilter: {prob: 0.1}\n"
                        << kModules << "inspector:\n  PerformanceInspector: {baseFileName: " << dir << "/perf}\n"
                        << "logger:\n  FileLogger: {infoFileName: " << dir << "/info.log}\n";
  const std::string cloud = test::data_path("libpointmatcher/outdoor-cloud.00000.vtk");
  const std::string out = run(std::string(ROBICP_CLI) + " register -r " + cloud + " -p " + cloud + " -c " + config);
  ASSERT_TRUE(contains(out, "status: ")) << out;
  EXPECT_EQ(file_text(dir + "/info.log"), out);
  const std::string times = file_text(dir + "/perf-times.csv");
  EXPECT_TRUE(contains(times, "stage,seconds\n")) << times;
  EXPECT_TRUE(contains(times, "\ntotal,")) << times;
}

// README's "libpointmatcher compatibility" table is the command's output, so it cannot go stale.
TEST(LibpointmatcherCompat, ReadmeModuleTableIsListMarkdown) {
  const std::string readme = file_text(std::string(ROBICP_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- robicp list --markdown -->\n", end = "<!-- end of robicp list --markdown -->";
  const size_t b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos) << "README.md has no " << begin;
  ASSERT_NE(e, std::string::npos) << "README.md has no " << end;
  const std::string table = readme.substr(b + begin.size(), e - b - begin.size());
  EXPECT_EQ(table, run(std::string(ROBICP_CLI) + " list --markdown"))
      << "regenerate README's table with build/robicp list --markdown";
}
