#include <filesystem>

#include "robicp/error.hpp"
#include "robicp/view/page.hpp"

namespace robicp::view {

std::string write_views(const std::string& dir, const Eigen::Matrix3Xf& reference, const std::vector<TracedRun>& runs,
                        const PageOptions& options, int panel_size) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create " + dir + ": " + ec.message());
  const Eigen::Matrix3Xf shown = decimate(reference, options.point_budget);
  std::vector<Scene> scenes;
  for (const TracedRun& run : runs) scenes.push_back(scene_of(shown, run));
  const std::string png = dir + "/registration.png", html = dir + "/view.html";
  write_png(png, render(scenes, panel_size));
  std::string report = "view: " + png + "\n";
  const std::string why = write_page(html, reference, runs, options);
  return report + (why.empty() ? "view: " + html + "\n" : "view: no " + html + ": " + why + "\n");
}

}  // namespace robicp::view
