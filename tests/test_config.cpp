// YAML configs with libpointmatcher's names: valid ones build, broken ones name what is wrong and what is valid.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "robicp/pipeline/config.hpp"

using namespace robicp;

namespace {
// The message of the ConfigError thrown by parsing `yaml` ("" if none).
std::string config_error(const std::string& yaml) {
  try {
    parse_pipeline(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(Config, DefaultIsThePapersTableII) {
  const Pipeline p = default_pipeline();
  ASSERT_EQ(p.reading_filters.size(), 3u);
  EXPECT_EQ(p.reading_filters[0]->name(), "SurfaceNormalDataPointsFilter");
  EXPECT_EQ(p.reading_filters[1]->name(), "MaxDensityDataPointsFilter");
  EXPECT_EQ(p.reading_filters[2]->name(), "RandomSamplingDataPointsFilter");
  EXPECT_EQ(p.matcher.knn, 3);
  ASSERT_EQ(p.outlier_filters.size(), 1u);
  EXPECT_EQ(p.outlier_filters[0]->name(), "RobustOutlierFilter");
  EXPECT_EQ(p.minimizer->name(), "PointToPlaneErrorMinimizer");
  EXPECT_EQ(p.checkers.size(), 2u);
}

// README's YAML blocks are configs a user will paste: the full one parses as is, a partial one with the
// default's other sections.
TEST(Config, ReadmeYamlBlocksParse) {
  std::ifstream in(std::string(ROBICP_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  int blocks = 0;
  for (size_t at = readme.find("```yaml\n"); at != std::string::npos; at = readme.find("```yaml\n", at)) {
    at += 8;
    const size_t end = readme.find("```", at);
    ASSERT_NE(end, std::string::npos);
    std::string yaml = readme.substr(at, end - at);
    if (!contains(yaml, "errorMinimizer")) {  // a partial block: the default with these sections replaced
      const std::string base = default_config_yaml();
      yaml = base.substr(0, base.find("matcher:")) + yaml + base.substr(base.find("errorMinimizer:"));
    }
    EXPECT_EQ(config_error(yaml), "") << "README block " << blocks << ":\n" << yaml;
    ++blocks;
  }
  EXPECT_GE(blocks, 2);
}

TEST(Config, LibpointmatcherConfigRunsUnchanged) {
  // As libpointmatcher writes them: inspector and logger, modules with and without parameters.
  const Pipeline p = parse_pipeline(R"(
readingDataPointsFilters:
  - RandomSamplingDataPointsFilter:
      prob: 0.5
referenceDataPointsFilters:
  - SurfaceNormalDataPointsFilter:
      knn: 10
matcher:
  KDTreeMatcher:
    knn: 3
    epsilon: 3.16
    maxDist: 2.0
outlierFilters:
  - TrimmedDistOutlierFilter:
      ratio: 0.75
  - RobustOutlierFilter:
      robustFct: cauchy
      tuning: 0.8
      scaleEstimator: mad
errorMinimizer:
  PointToPlaneErrorMinimizer
transformationCheckers:
  - CounterTransformationChecker:
      maxIterationCount: 40
  - DifferentialTransformationChecker:
      minDiffRotErr: 0.001
      minDiffTransErr: 0.01
      smoothLength: 4
  - BoundTransformationChecker:
      maxRotationNorm: 0.80
      maxTranslationNorm: 15.00
inspector:
  NullInspector
logger:
  FileLogger
)");
  EXPECT_EQ(p.outlier_filters.size(), 2u);
  EXPECT_EQ(p.matcher.knn, 3);
  EXPECT_FLOAT_EQ(p.matcher.max_dist, 2.0f);
  EXPECT_EQ(p.checkers.size(), 3u);
}

TEST(Config, UnknownModuleListsValidOnes) {
  const std::string e = config_error("errorMinimizer: PointToSurfaceErrorMinimizer\ntransformationCheckers: [CounterTransformationChecker]\n");
  EXPECT_TRUE(contains(e, "test.yaml:1")) << e;
  EXPECT_TRUE(contains(e, "PointToSurfaceErrorMinimizer")) << e;
  EXPECT_TRUE(contains(e, "PointToPlaneErrorMinimizer")) << e;
}

TEST(Config, UnknownParameterListsValidOnes) {
  const std::string e = config_error(R"(
outlierFilters:
  - TrimmedDistOutlierFilter: {ratoi: 0.5}
errorMinimizer: PointToPointErrorMinimizer
transformationCheckers: [CounterTransformationChecker]
)");
  EXPECT_TRUE(contains(e, "test.yaml:3")) << e;
  EXPECT_TRUE(contains(e, "ratoi")) << e;
  EXPECT_TRUE(contains(e, "ratio")) << e;
}

TEST(Config, OutOfRangeValuesAreNamed) {
  const std::string base = "errorMinimizer: PointToPointErrorMinimizer\ntransformationCheckers: [CounterTransformationChecker]\n";
  std::string e = config_error("matcher: {KDTreeMatcher: {knn: 0}}\n" + base);
  EXPECT_TRUE(contains(e, "knn")) << e;
  e = config_error("outlierFilters: [{TrimmedDistOutlierFilter: {ratio: 1.5}}]\n" + base);
  EXPECT_TRUE(contains(e, "ratio") && contains(e, "1.5")) << e;
  e = config_error("outlierFilters: [{TrimmedDistOutlierFilter: {ratio: 0}}]\n" + base);
  EXPECT_TRUE(contains(e, "ratio")) << e;
  e = config_error("outlierFilters: [{RobustOutlierFilter: {robustFct: cauchy, tuning: -1}}]\n" + base);
  EXPECT_TRUE(contains(e, "tuning")) << e;
  e = config_error("outlierFilters: [{RobustOutlierFilter: {robustFct: banana}}]\n" + base);
  EXPECT_TRUE(contains(e, "banana") && contains(e, "cauchy")) << e;
}

TEST(Config, BrokenYamlGivesTheLine) {
  const std::string e = config_error("matcher:\n  KDTreeMatcher: {knn: 3\n");
  EXPECT_TRUE(contains(e, "test.yaml:")) << e;
  EXPECT_TRUE(contains(e, "invalid YAML")) << e;
}

TEST(Config, UnknownTopLevelKey) {
  const std::string e = config_error("outlierFilter: []\nerrorMinimizer: PointToPointErrorMinimizer\n");
  EXPECT_TRUE(contains(e, "outlierFilter") && contains(e, "outlierFilters")) << e;
}

TEST(Config, EveryModuleIsDocumented) {
  const Registries& r = registries();
  std::vector<ModuleSpec> all = r.data_filters.modules();
  for (const auto& v : {r.outlier_filters.modules(), r.error_minimizers.modules(), r.checkers.modules()})
    all.insert(all.end(), v.begin(), v.end());
  EXPECT_GE(all.size(), 18u);
  for (const auto& m : all) {
    EXPECT_FALSE(m.doc.empty()) << m.name;
    for (const auto& p : m.params) EXPECT_FALSE(p.doc.empty()) << m.name << "." << p.name;
  }
}

// Each module's spec() and create() sit on one class: what a name creates answers to that name.
template <class Base>
void expect_creates_itself(const Registry<Base>& registry) {
  for (const ModuleSpec& m : registry.modules()) EXPECT_EQ(registry.create(m.name)->name(), m.name);
}

TEST(Config, EveryModuleCreatesItselfFromItsDefaults) {
  const Registries& r = registries();
  expect_creates_itself(r.data_filters);
  expect_creates_itself(r.outlier_filters);
  expect_creates_itself(r.error_minimizers);
  expect_creates_itself(r.checkers);
}
