#pragma once
// A whole mapping run (`robicp map`): scan-to-map ICP along a sequence, its outputs written to a folder and
// summarised on stdout; and the TUM trajectories that `map-eval` and `map-plot` read.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <optional>
#include <vector>

#include "robicp/mapping/mapper.hpp"
#include "robicp/mapping/trajectory.hpp"

namespace robicp::mapping {

struct MapOptions {
  std::string sequence;  // open_sequence()'s spec
  std::string preset = "paper";  // "paper" (default_mapping_pipeline) or "odometry" (odometry_preset.hpp)
  std::string config;    // pipeline YAML; empty: the preset's
  std::string filter;    // a Table III filter by name (paper_filter()) replacing the pipeline's outlier stage
  double parameter = 1;  // that filter's parameter
  std::string odometry;  // TUM poses to take each prior from; empty: constant velocity
  std::string out = "map-out", label;  // output folder; the run's name on the plot (empty: the filter's)
  int scans = 0;         // only the first N scans (0: all)
  bool offline = false;
  bool density_given = false;  // --max-density was given: the odometry preset keeps it  // no window: every scan stays in the map
  bool progress = true;  // a progress bar on stderr
  std::uint64_t seed = 1;
  MapperOptions mapper;
};

// Maps the sequence and writes out/{trajectory.tum, ground_truth.tum, scans.csv, map.ply, trajectory.png}
// (no plot, with a warning, without gnuplot). Throws robicp::Error on a bad sequence, config or odometry.
// Returns the recorded registration of o.mapper.trace_scan, if that scan was registered onto a map.
std::optional<TracedScan> run_map(MapOptions o);

// The poses of a TUM trajectory file, in order.
std::vector<Eigen::Isometry3d> read_trajectory(const std::string& tum_path);
// Travelled length, end-point error and relative errors on one line, the KITTI metric on a second, prefixed by `what`.
void print_trajectory_error(const char* what, const TrajectoryError& e);

}  // namespace robicp::mapping
