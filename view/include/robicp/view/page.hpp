#pragma once
// view.html: the registrations in 3D (three.js, inlined), before / after, an iteration slider, the numbers.
#include <string>
#include <vector>

#include "robicp/view/scene.hpp"

namespace robicp::view {

struct PageOptions {
  Eigen::Index point_budget = 200000;  // points in the page, all clouds together (half for the reference)
  std::string three_dir;               // the npm package three/ (build/three.module.min.js, examples/jsm/...)
};

// Where the build put three.js: $ROBICP_THREE_DIR if set, else the build's npm folder ("" if none).
std::string default_three_dir();
// Writes the page; returns "" or why it is not written (three.js missing, file not writable).
std::string write_page(const std::string& path, const Eigen::Matrix3Xf& reference, const std::vector<TracedRun>& runs,
                       const PageOptions& options);

}  // namespace robicp::view

namespace robicp::view {

// `register --view DIR`: DIR/registration.png (render of every run, one column each) and DIR/view.html.
// Creates DIR; returns what was written, one line a file, and why the page is missing if it is.
std::string write_views(const std::string& dir, const Eigen::Matrix3Xf& reference, const std::vector<TracedRun>& runs,
                        const PageOptions& options, int panel_size = 360);

}  // namespace robicp::view
