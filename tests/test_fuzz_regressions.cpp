// Inputs the fuzz targets (fuzz/) found crashing, each with its defined answer now: a ConfigError naming the
// source and line, or a valid (here empty) cloud. The reader bugs were undefined behaviour that only a
// sanitizer build shows (scripts/fuzz.sh); the tests pin the answer for every build.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using ::testing::HasSubstr;

namespace {

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = test::temp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

void expect_config_error(const std::string& yaml, const std::vector<std::string>& parts) {
  try {
    parse_pipeline(yaml, "<fuzz>");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("<fuzz>"));
    for (const std::string& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
  }
}

}  // namespace

// fuzz_ply: zero vertices without a z property offset the null data of an empty matrix (UBSan).
TEST(FuzzRegression, PlyZeroVerticesWithoutZ) {
  const std::string bytes(
      "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property list char int idx\nend_header\n\0\0\x80?\0\0\0@\xff",
      134);
  const PointCloud c = read_cloud(write_bytes("zero_vertices.ply", bytes));
  EXPECT_EQ(c.size(), 0);
  EXPECT_NO_THROW(c.check_consistent());
}

// fuzz_pcd: the same through PCD, HEIGHT 0 making WIDTH * HEIGHT = 0 points.
TEST(FuzzRegression, PcdZeroPointsWithoutZ) {
  const std::string bytes(
      "FIELDS x y rgb \xff\xff\xff\xf8*\nSIZE 8 8 1 2\nTYPE F F U I\nCOUNT 1 1 3 1\nWIDTH 1\nHEIGHT 0\nDATA binary\n"
      "\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0-\0\0\0",
      111);
  const PointCloud c = read_cloud(write_bytes("zero_points.pcd", bytes));
  EXPECT_EQ(c.size(), 0);
  EXPECT_NO_THROW(c.check_consistent());
}

// fuzz_config: "? :" (a top-level key that is itself a map) escaped as yaml-cpp's TypedBadConversion.
TEST(FuzzRegression, ConfigComplexKey) { expect_config_error("? :", {"<fuzz>:1:", "top-level key", "list or map"}); }

TEST(FuzzRegression, ConfigNullKey) { expect_config_error("~: 1\n", {"<fuzz>:1:", "top-level key", "found nothing"}); }

// The same conversion for keys that are lists or maps, at the top level, as a module name and as a parameter.
TEST(FuzzRegression, ConfigListOrMapKeys) {
  expect_config_error("[a, b]: 1\n", {"top-level key", "list or map"});
  expect_config_error("errorMinimizer: {[x]: {}}\n", {"module name", "list or map"});
  expect_config_error("errorMinimizer: {PointToPointErrorMinimizer: {{a: 1}: 2}}\n",
                      {"parameter name of 'PointToPointErrorMinimizer'", "list or map"});
}
