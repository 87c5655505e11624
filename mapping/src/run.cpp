#include "robicp/mapping/run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "robicp/datasets/pose_files.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/mapping/defaults.hpp"
#include "robicp/mapping/odometry_preset.hpp"
#include "robicp/mapping/plot.hpp"
#include "robicp/mapping/sequence.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/support/progress.hpp"

namespace robicp::mapping {

namespace {
constexpr double kScanPeriod = 0.1;  // timestamps of sequences without any: 10 Hz

bool odometry_preset(const MapOptions& o) {
  if (o.preset != "paper" && o.preset != "odometry") throw Error("--preset '" + o.preset + "': expected paper or odometry");
  return o.preset == "odometry";
}

Pipeline make_pipeline(const MapOptions& o) {
  Pipeline p = !o.config.empty() ? load_pipeline(o.config) : odometry_preset(o) ? odometry_pipeline() : default_mapping_pipeline();
  if (!o.filter.empty()) {
    const PaperFilter f = paper_filter(o.filter, o.parameter);
    p.outlier_filters = {registries().outlier_filters.create(f.module, f.params)};
  }
  return p;
}

void write_tum(const std::string& path, const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<study::PoseEntry> out;
  for (size_t i = 0; i < poses.size(); ++i) out.push_back({"", kScanPeriod * static_cast<double>(i), poses[i]});
  study::write_tum_poses(path, out);
}

void write_records(const std::string& path, const std::vector<ScanRecord>& records) {
  std::ofstream f(path);
  f << "scan,status,iterations,degenerate,seconds,reading_points,map_points,gate,message\n";
  for (const auto& r : records)
    f << r.index << "," << r.status << "," << r.iterations << "," << r.degenerate << "," << r.seconds << ","
      << r.reading_points << "," << r.map_points << "," << r.gate << ",\"" << r.message << "\"\n";
  if (!f.flush()) throw FileError(path, "", "cannot write");
}

std::vector<Eigen::Isometry3d> read_odometry(const MapOptions& o, int n) {
  if (o.odometry.empty()) return {};
  std::vector<Eigen::Isometry3d> odometry = read_trajectory(o.odometry);
  if (static_cast<int>(odometry.size()) < n)
    throw FileError(o.odometry, "", "has " + std::to_string(odometry.size()) + " poses, the sequence " + std::to_string(n));
  return odometry;
}

// Each scan registered against the map from its prior; `truth` gets the sequence's poses.
void map_scans(const study::Dataset& seq, int n, const std::vector<Eigen::Isometry3d>& odometry, bool progress,
               Mapper& mapper, std::vector<Eigen::Isometry3d>& truth) {
  Progress bar("map", n);
  for (int i = 0; i < n; ++i) {
    truth.push_back(seq.pose(i));
    const Eigen::Isometry3d prior = i == 0 ? seq.pose(0)  // the map's frame is the sequence's
                                    : odometry.empty() ? mapper.predict()
                                                       : mapper.predict(odometry[static_cast<size_t>(i - 1)], odometry[static_cast<size_t>(i)]);
    mapper.add(seq.scan(i), prior);
    if (progress) bar.add(1);
  }
  if (progress) bar.finish();
}

// The farthest point of a scan from its sensor (m): the reach the adaptive gate's rotation term uses.
double scan_reach(const PointCloud& scan) {
  double reach = 0;
  for (Index i = 0; i < scan.size(); ++i)
    if (scan.points.col(i).allFinite()) reach = std::max(reach, static_cast<double>(scan.points.col(i).norm()));
  return reach;
}

void print_summary(const Mapper& mapper, int n, const std::string& name) {
  std::vector<double> times;
  for (const auto& r : mapper.records()) times.push_back(r.seconds);
  std::sort(times.begin(), times.end());
  int failed = 0, degenerate = 0;
  for (const auto& r : mapper.records()) failed += r.status == "failed" || r.status == "rejected", degenerate += r.degenerate;
  std::printf("%d scans of %s; per scan: median %.0f ms, 95th percentile %.0f ms; map %lld points (%d scans); %d failed or rejected, %d degenerate\n",
              n, name.c_str(), 1e3 * times[times.size() / 2], 1e3 * times[std::min(times.size() - 1, times.size() * 95 / 100)],
              static_cast<long long>(mapper.map().size()), mapper.map().scans(), failed, degenerate);
}
}  // namespace

std::optional<TracedScan> run_map(MapOptions o) {
  const auto seq = open_sequence(o.sequence, o.seed);
  const int n = o.scans > 0 ? std::min(o.scans, seq->size()) : seq->size();
  if (n < 1) throw Error(o.sequence + ": no scan");
  if (o.offline) o.mapper.window = {0, 0, o.mapper.window.max_density, o.mapper.window.cell};
  o.mapper.seed = o.seed;
  const std::vector<Eigen::Isometry3d> odometry = read_odometry(o, n);
  if (odometry_preset(o)) o.mapper = odometry_mapper_options(o.mapper, scan_reach(seq->scan(0)), o.density_given);
  Mapper mapper(make_pipeline(o), o.mapper);
  std::vector<Eigen::Isometry3d> truth;
  map_scans(*seq, n, odometry, o.progress, mapper, truth);

  std::filesystem::create_directories(o.out);
  std::vector<Eigen::Isometry3d> est;
  for (const auto& r : mapper.records()) est.push_back(r.pose);
  write_tum(o.out + "/trajectory.tum", est);
  write_tum(o.out + "/ground_truth.tum", truth);
  write_records(o.out + "/scans.csv", mapper.records());
  write_cloud(o.out + "/map.ply", mapper.map().cloud());

  print_summary(mapper, n, seq->name());
  if (n >= 2) print_trajectory_error("against the sequence's ground truth", evaluate(est, truth));
  const std::string label = o.label.empty() ? (o.filter.empty() ? std::string("robicp") : o.filter + " " + std::to_string(o.parameter)) : o.label;
  try {
    plot_trajectories(o.out + "/trajectory.png", {{label, est}}, nullptr, seq->name());
  } catch (const Error& e) {
    std::fprintf(stderr, "robicp: warning: no plot: %s\n", e.what());
  }
  std::printf("wrote %s/{trajectory.tum, ground_truth.tum, scans.csv, map.ply, trajectory.png}\n", o.out.c_str());
  return mapper.traced();
}

std::vector<Eigen::Isometry3d> read_trajectory(const std::string& tum_path) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& x : study::read_tum_poses(tum_path)) out.push_back(x.pose);
  return out;
}

void print_trajectory_error(const char* what, const TrajectoryError& e) {
  std::printf("%s: travelled %.1f m; end point %.3f m (%.2f %%), %.2f deg; relative error per %.0f m: %.2f %%, %.4f deg/m (%d segments)\n",
              what, e.length, e.end_translation, 100 * e.end_translation / std::max(e.length, 1e-9), e.end_rotation_deg,
              e.segment, e.rpe_translation_percent, e.rpe_rotation_deg_per_m, e.segments);
  if (e.kitti.segments == 0) {
    std::printf("%s: KITTI metric (100-800 m segments): n/a: trajectory shorter than 100 m\n", what);
    return;
  }
  std::printf("%s: KITTI metric (100-800 m segments every 10 scans): %.2f %% translation, %.4f deg/m (%.2f deg/100 m) rotation (%d segments)\n",
              what, e.kitti.translation_percent, e.kitti.rotation_deg_per_m, 100 * e.kitti.rotation_deg_per_m, e.kitti.segments);
}

}  // namespace robicp::mapping
