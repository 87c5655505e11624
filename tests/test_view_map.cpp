// `robicp map --view DIR --view-scan N`: one scan's registration onto the map, drawn as `register --view` draws one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "robicp/view/image.hpp"
#include "support/test_support.hpp"

using namespace robicp;
namespace fs = std::filesystem;

namespace {
int run_map(const std::string& args, std::string& out) {
  const std::string log = test::fresh_path("view_map.log");
  const int rc = std::system((std::string(ROBICP_CLI) + " map --sequence sim:route --no-progress " + args + " > " +
                              log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  out = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(ViewMap, TheChosenScanIsDrawnOntoItsMap) {
  const std::string dir = test::fresh_path("view_map"), out_dir = test::fresh_path("view_map_out");
  std::string out;
  ASSERT_EQ(run_map("--scans 4 --view-scan 2 --view " + dir + " --out " + out_dir, out), 0) << out;
  const view::Image png = view::read_png(dir + "/registration.png");
  EXPECT_EQ(png.width, 360 + 2 * 6);  // one column: one registration
  EXPECT_GT(png.height, 2 * 360);     // top before, top after, side after
  EXPECT_TRUE(fs::exists(out_dir + "/trajectory.tum"));  // the map run's own outputs as without --view
}

TEST(ViewMap, TheFirstScanHasNoMapToBeRegisteredOnto) {
  std::string out;
  EXPECT_NE(run_map("--scans 3 --view-scan 0 --view " + test::fresh_path("view_map0") + " --out " +
                        test::fresh_path("view_map0_out"), out), 0);
  EXPECT_NE(out.find("--view-scan 0: that scan was not registered onto a map"), std::string::npos) << out;
}
