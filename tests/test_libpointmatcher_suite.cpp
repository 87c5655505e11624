// libpointmatcher's ICP regression suite (its utest/ui/icp/GeneralTests.cpp) through robicp's library: every
// config of icp_data/ registers cloud.00001 (reading) onto cloud.00000 (reference) from the identity, and
// passes when it lands where libpointmatcher's own run (NAME.ref_trans) does, by libpointmatcher's criterion.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "support/test_support.hpp"

using namespace robicp;
namespace fs = std::filesystem;

namespace {
const std::string kSuiteDir = test::data_path("libpointmatcher/icp_data");

// The configs the suite runs: every NAME.yaml but the two that must be refused.
std::vector<std::string> suite_configs() {
  std::vector<std::string> names;
  if (!fs::is_directory(kSuiteDir)) return names;
  for (const auto& e : fs::directory_iterator(kSuiteDir)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() == ".yaml" && stem.rfind("badIcpConfig_", 0) != 0) names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  return names;
}

Eigen::Matrix4d read_matrix(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) in >> m(i / 4, i % 4);
  if (!in) ADD_FAILURE() << "cannot read a 4x4 matrix from " << path;
  return m;
}

// GeneralTests.cpp's median: the element at n/2 of the sorted values, no averaging.
double upper_median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// GeneralTests.cpp's relative error: median |T p - T_ref p| / median |T p|, coordinate-wise absolute values of
// the homogeneous points (x, y, z and the 1, as libpointmatcher's features hold them) pooled.
double relative_error(const Matrix3Xf& points, const Eigen::Matrix4d& T, const Eigen::Matrix4d& T_ref) {
  std::vector<double> diff, data;
  diff.reserve(4 * static_cast<size_t>(points.cols()));
  data.reserve(diff.capacity());
  for (Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector4d p = points.col(i).cast<double>().homogeneous();
    const Eigen::Vector4d a = T * p, b = T_ref * p;
    for (int c = 0; c < 4; ++c) {
      diff.push_back(std::abs(a[c] - b[c]));
      data.push_back(std::abs(a[c]));
    }
  }
  return upper_median(diff) / upper_median(data);
}

class LibpointmatcherSuite : public testing::TestWithParam<std::string> {};
}  // namespace

TEST_P(LibpointmatcherSuite, LandsWhereLibpointmatcherDoes) {
  const std::string config = kSuiteDir + "/" + GetParam() + ".yaml";
  const PointCloud reference = read_cloud(test::data_path("libpointmatcher/outdoor-cloud.00000.vtk"));
  const PointCloud reading = read_cloud(test::data_path("libpointmatcher/outdoor-cloud.00001.vtk"));
  Pipeline pipeline;
  ASSERT_NO_THROW(pipeline = load_pipeline(config)) << config;
  const Result r = Icp(std::move(pipeline))(reading, reference);
  ASSERT_TRUE(r.ok()) << config << ": " << r.message;
  const double error = relative_error(reading.points, r.transform.matrix(), read_matrix(kSuiteDir + "/" + GetParam() + ".ref_trans"));
  RecordProperty("relative_error", std::to_string(error));
  EXPECT_LT(error, 0.05) << config << " (" << r.iterations << " iterations, " << to_string(r.status) << ")";
}

INSTANTIATE_TEST_SUITE_P(IcpData, LibpointmatcherSuite, testing::ValuesIn(suite_configs()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(LibpointmatcherSuite);

TEST(LibpointmatcherSuite, HasTheTwentyOneConfigs) { EXPECT_EQ(suite_configs().size(), 21u) << kSuiteDir; }

namespace {
std::string load_error(const std::string& path) {
  try {
    load_pipeline(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

// badIcpConfig_InvalidModuleType.yaml's first line is the section FAKE_MODULE_NAME.
TEST(LibpointmatcherSuite, RefusesAnUnknownSectionNamingFileLineAndSection) {
  const std::string path = kSuiteDir + "/badIcpConfig_InvalidModuleType.yaml";
  const std::string e = load_error(path);
  EXPECT_TRUE(contains(e, path + ":1:")) << e;
  EXPECT_TRUE(contains(e, "FAKE_MODULE_NAME")) << e;
  EXPECT_TRUE(contains(e, "readingDataPointsFilters")) << e;  // what is valid
}

// badIcpConfig_InvalidParameter.yaml gives RandomSamplingDataPointsFilter (line 2) a parameter FAKE_PARAM.
TEST(LibpointmatcherSuite, RefusesAnUnknownParameterNamingFileLineModuleAndParameter) {
  const std::string path = kSuiteDir + "/badIcpConfig_InvalidParameter.yaml";
  const std::string e = load_error(path);
  EXPECT_TRUE(contains(e, path + ":2:")) << e;
  EXPECT_TRUE(contains(e, "RandomSamplingDataPointsFilter")) << e;
  EXPECT_TRUE(contains(e, "FAKE_PARAM")) << e;
  EXPECT_TRUE(contains(e, "prob")) << e;  // what is valid
}
