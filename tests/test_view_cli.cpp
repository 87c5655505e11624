// `robicp register --view`: the files it writes, one column per --config, and the page's absence explained.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "robicp/io/io.hpp"
#include "robicp/view/image.hpp"
#include "support/test_support.hpp"

using namespace robicp;
namespace fs = std::filesystem;

namespace {
// Runs the tool with `env` before it; returns its exit status, its output in `out`.
int run_register(const std::string& env, const std::string& args, std::string& out) {
  const std::string log = test::fresh_path("view_cli.log");
  const int rc = std::system((env + " " + ROBICP_CLI + " register " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  out = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string room_pair_args() {
  const PointCloud room = test::make_room(4000, 5);
  PointCloud moved = room;
  moved.transform(Eigen::Isometry3d(Eigen::Translation3d(0.1, -0.05, 0.02)));
  const std::string ref = test::fresh_path("view_ref.xyz"), reading = test::fresh_path("view_reading.xyz");
  write_cloud(ref, room);
  write_cloud(reading, moved);
  return "-r " + ref + " -p " + reading;
}
}  // namespace

TEST(ViewCli, TwoConfigsGiveTwoColumnsAndAPage) {
  const std::string dir = test::fresh_path("view_two"), configs = std::string(ROBICP_SOURCE_DIR) + "/docs/configs/";
  std::string out;
  ASSERT_EQ(run_register("", room_pair_args() + " -c " + configs + "cauchy_mad.yaml -c " + configs + "l2.yaml --view " +
                                 dir + " --view-size 100", out), 0) << out;
  EXPECT_NE(out.find("== " + configs + "l2.yaml =="), std::string::npos) << out;
  const view::Image png = view::read_png(dir + "/registration.png");
  EXPECT_EQ(png.width, 2 * 100 + 3 * 6);  // two panels of 100 pixels and three gaps
  if (out.find("view: no ") == std::string::npos) EXPECT_GT(fs::file_size(dir + "/view.html"), 100000u);
}

TEST(ViewCli, WithoutThreeJsThePngIsWrittenAndThePageExplained) {
  const std::string dir = test::fresh_path("view_nothree");
  std::string out;
  ASSERT_EQ(run_register("ROBICP_THREE_DIR=/nonexistent", room_pair_args() + " --view " + dir, out), 0) << out;
  EXPECT_TRUE(fs::exists(dir + "/registration.png"));
  EXPECT_FALSE(fs::exists(dir + "/view.html"));
  EXPECT_NE(out.find("three.js not found in /nonexistent"), std::string::npos) << out;
}
