#pragma once
// The trajectories seen from above, several runs on one plot like the paper's Fig. 4, each run's end point
// marked, the reference in black: a PNG through gnuplot (data and script kept next to it).
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace robicp::mapping {

struct Run {
  std::string label;
  std::vector<Eigen::Isometry3d> poses;
};

// Throws robicp::Error if gnuplot is missing or fails (its messages in the error).
void plot_trajectories(const std::string& png, const std::vector<Run>& runs, const Run* reference,
                       const std::string& title);

}  // namespace robicp::mapping
