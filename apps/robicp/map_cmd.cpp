// `robicp map`, `map-eval`, `map-plot`: scan-to-map ICP mapping along a sequence, its evaluation against a
// reference trajectory, and the trajectories of several runs on one plot (the paper's Fig. 4).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/mapping/defaults.hpp"
#include "robicp/mapping/mapper.hpp"
#include "robicp/mapping/plot.hpp"
#include "robicp/mapping/sequence.hpp"
#include "robicp/mapping/trajectory.hpp"
#include "robicp/outliers/paper_filters.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/study/datasets/pose_files.hpp"
#include "robicp/study/progress.hpp"

namespace robicp::cli {

namespace {
namespace fs = std::filesystem;

struct MapOptions {
  std::string sequence, config, filter, odometry, out = "map-out", label;
  double parameter = 1;
  int scans = 0;
  bool offline = false, progress = true;
  std::uint64_t seed = 1;
  mapping::MapperOptions mapper;
};

constexpr double kScanPeriod = 0.1;  // timestamps of sequences without any: 10 Hz

Pipeline make_pipeline(const MapOptions& o) {
  Pipeline p = o.config.empty() ? mapping::default_mapping_pipeline() : load_pipeline(o.config);
  if (!o.filter.empty()) {
    const PaperFilter f = paper_filter(o.filter, o.parameter);
    p.outlier_filters = {registries().outlier_filters.create(f.module, f.params)};
  }
  return p;
}

std::vector<study::PoseEntry> entries(const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<study::PoseEntry> out;
  for (size_t i = 0; i < poses.size(); ++i) out.push_back({"", kScanPeriod * static_cast<double>(i), poses[i]});
  return out;
}

std::vector<Eigen::Isometry3d> poses_of(const std::vector<study::PoseEntry>& e) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& x : e) out.push_back(x.pose);
  return out;
}

void write_records(const std::string& path, const std::vector<mapping::ScanRecord>& records) {
  std::ofstream f(path);
  f << "scan,status,iterations,degenerate,seconds,reading_points,map_points,message\n";
  for (const auto& r : records)
    f << r.index << "," << r.status << "," << r.iterations << "," << r.degenerate << "," << r.seconds << ","
      << r.reading_points << "," << r.map_points << ",\"" << r.message << "\"\n";
  if (!f.flush()) throw FileError(path, "", "cannot write");
}

void print_error(const char* what, const mapping::TrajectoryError& e) {
  std::printf("%s: travelled %.1f m; end point %.3f m (%.2f %%), %.2f deg; relative error per %.0f m: %.2f %%, %.4f deg/m (%d segments)\n",
              what, e.length, e.end_translation, 100 * e.end_translation / std::max(e.length, 1e-9), e.end_rotation_deg,
              e.segment, e.rpe_translation_percent, e.rpe_rotation_deg_per_m, e.segments);
}

void run_map(MapOptions o) {
  const auto seq = mapping::open_sequence(o.sequence, o.seed);
  const int n = o.scans > 0 ? std::min(o.scans, seq->size()) : seq->size();
  if (n < 1) throw Error(o.sequence + ": no scan");
  if (o.offline) o.mapper.window = {0, 0, o.mapper.window.max_density, o.mapper.window.cell};
  o.mapper.seed = o.seed;
  std::vector<Eigen::Isometry3d> odometry;
  if (!o.odometry.empty()) {
    odometry = poses_of(study::read_tum_poses(o.odometry));
    if (static_cast<int>(odometry.size()) < n)
      throw FileError(o.odometry, "", "has " + std::to_string(odometry.size()) + " poses, the sequence " + std::to_string(n));
  }
  mapping::Mapper mapper(make_pipeline(o), o.mapper);
  std::vector<Eigen::Isometry3d> truth;
  study::Progress bar("map", n);
  for (int i = 0; i < n; ++i) {
    truth.push_back(seq->pose(i));
    const Eigen::Isometry3d prior = i == 0 ? seq->pose(0)  // the map's frame is the sequence's
                                    : odometry.empty() ? mapper.predict()
                                                       : mapper.predict(odometry[static_cast<size_t>(i - 1)], odometry[static_cast<size_t>(i)]);
    mapper.add(seq->scan(i), prior);
    if (o.progress) bar.add(1);
  }
  if (o.progress) bar.finish();

  fs::create_directories(o.out);
  std::vector<Eigen::Isometry3d> est;
  for (const auto& r : mapper.records()) est.push_back(r.pose);
  study::write_tum_poses(o.out + "/trajectory.tum", entries(est));
  study::write_tum_poses(o.out + "/ground_truth.tum", entries(truth));
  write_records(o.out + "/scans.csv", mapper.records());
  write_cloud(o.out + "/map.ply", mapper.map().cloud());

  std::vector<double> times;
  for (const auto& r : mapper.records()) times.push_back(r.seconds);
  std::sort(times.begin(), times.end());
  int failed = 0, degenerate = 0;
  for (const auto& r : mapper.records()) failed += r.status == "failed" || r.status == "rejected", degenerate += r.degenerate;
  std::printf("%d scans of %s; per scan: median %.0f ms, 95th percentile %.0f ms; map %lld points (%d scans); %d failed or rejected, %d degenerate\n",
              n, seq->name().c_str(), 1e3 * times[times.size() / 2], 1e3 * times[std::min(times.size() - 1, times.size() * 95 / 100)],
              static_cast<long long>(mapper.map().size()), mapper.map().scans(), failed, degenerate);
  if (n >= 2) print_error("against the sequence's ground truth", mapping::evaluate(est, truth));
  const std::string label = o.label.empty() ? (o.filter.empty() ? std::string("robicp") : o.filter + " " + std::to_string(o.parameter)) : o.label;
  try {
    mapping::plot_trajectories(o.out + "/trajectory.png", {{label, est}}, nullptr, seq->name());
  } catch (const Error& e) {
    std::fprintf(stderr, "robicp: warning: no plot: %s\n", e.what());
  }
  std::printf("wrote %s/{trajectory.tum, ground_truth.tum, scans.csv, map.ply, trajectory.png}\n", o.out.c_str());
}
}  // namespace

void add_map_commands(CLI::App& app) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* map = app.add_subcommand("map", "Scan-to-map ICP mapping along a sequence with a moving-window map");
  map->add_option("--sequence", o->sequence, "sim:route, eth:DIR, kitti:DIR (velodyne/, poses.txt, calib.txt), list:POSEFILE")->required();
  map->add_option("--config", o->config, "pipeline YAML (default: Table II's stages with Cauchy MAD 0.8, the reading thinned to 50 % first)")->check(CLI::ExistingFile);
  map->add_option("--filter", o->filter, "outlier filter of the paper instead of the config's (e.g. \"Var. Trim.\")");
  map->add_option("--param", o->parameter, "its parameter (k, lambda, ratio, distance)")->capture_default_str();
  map->add_option("--window", o->mapper.window.scans, "keep the last N scans in the map (0: no limit)")->capture_default_str();
  map->add_option("--window-distance", o->mapper.window.distance, "and only those within this distance (m; 0: off)")->capture_default_str();
  map->add_option("--max-density", o->mapper.window.max_density, "map points per m^3 (random decimation)")->capture_default_str();
  map->add_flag("--offline", o->offline, "no window: every scan stays in the map (the paper's offline ground truth)");
  map->add_option("--odometry", o->odometry, "TUM poses of an odometry to take the prior from (default: constant velocity)")->check(CLI::ExistingFile);
  map->add_option("--scans", o->scans, "only the first N scans");
  map->add_option("--out,-o", o->out, "output folder")->capture_default_str();
  map->add_option("--label", o->label, "the run's name on the plot");
  map->add_option("--seed", o->seed, "seed of every random choice")->capture_default_str();
  map->add_flag("!--no-progress", o->progress, "no progress bar");
  map->callback([o] { run_map(*o); });

  auto e = std::make_shared<std::pair<std::string, std::string>>();
  auto seg = std::make_shared<double>(10);
  CLI::App* ev = app.add_subcommand("map-eval", "End-point and relative pose error of a trajectory against a reference (TUM files)");
  ev->add_option("trajectory", e->first, "estimated trajectory (TUM)")->required()->check(CLI::ExistingFile);
  ev->add_option("reference", e->second, "reference trajectory (TUM), same scans")->required()->check(CLI::ExistingFile);
  ev->add_option("--segment", *seg, "segment length of the relative error (m)")->capture_default_str();
  ev->callback([e, seg] {
    print_error(e->first.c_str(), mapping::evaluate(poses_of(study::read_tum_poses(e->first)), poses_of(study::read_tum_poses(e->second)), *seg));
  });

  auto p = std::make_shared<std::tuple<std::vector<std::string>, std::string, std::string, std::string>>();
  CLI::App* pl = app.add_subcommand("map-plot", "Several trajectories seen from above on one plot, end points marked (Fig. 4)");
  pl->add_option("trajectories", std::get<0>(*p), "TUM files, each LABEL=FILE or FILE")->required();
  pl->add_option("--reference", std::get<1>(*p), "reference trajectory (TUM), drawn in black");
  pl->add_option("--out,-o", std::get<2>(*p), "PNG to write")->required();
  pl->add_option("--title", std::get<3>(*p), "title");
  pl->callback([p] {
    std::vector<mapping::Run> runs;
    for (const std::string& t : std::get<0>(*p)) {
      const auto eq = t.find('=');
      const std::string label = eq == std::string::npos ? fs::path(t).stem().string() : t.substr(0, eq);
      runs.push_back({label, poses_of(study::read_tum_poses(eq == std::string::npos ? t : t.substr(eq + 1)))});
    }
    std::unique_ptr<mapping::Run> ref;
    if (!std::get<1>(*p).empty()) ref = std::make_unique<mapping::Run>(mapping::Run{"reference", poses_of(study::read_tum_poses(std::get<1>(*p)))});
    mapping::plot_trajectories(std::get<2>(*p), runs, ref.get(), std::get<3>(*p));
    std::printf("wrote %s\n", std::get<2>(*p).c_str());
  });
}

}  // namespace robicp::cli
