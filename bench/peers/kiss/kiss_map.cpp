// kiss_map: KISS-ICP's odometry along a robicp mapping sequence (the scans `robicp map` reads), written as
// `robicp map` writes its run, so that `robicp map-eval` scores both alike (bench/peers/map_vs_kiss.sh).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "kiss_odometry.hpp"
#include "robicp/datasets/pose_files.hpp"
#include "robicp/error.hpp"
#include "robicp/mapping/run.hpp"
#include "robicp/mapping/sequence.hpp"

namespace robicp::peers {
namespace {

struct Args {
  std::string sequence, out = "kiss-out";
  int scans = 0;
  std::uint64_t seed = 1;
  KissOptions kiss;
};

constexpr double kScanPeriod = 0.1;  // robicp map's time stamps (mapping/src/run.cpp): 10 Hz

void write_tum(const std::string& path, const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<study::PoseEntry> out;
  for (std::size_t i = 0; i < poses.size(); ++i) out.push_back({"", kScanPeriod * static_cast<double>(i), poses[i]});
  study::write_tum_poses(path, out);
}

void write_scans(const std::string& path, const std::vector<KissScan>& scans) {
  std::ofstream f(path);
  f << "scan,ms,points,keypoints\n";
  for (std::size_t i = 0; i < scans.size(); ++i)
    f << i << "," << 1e3 * scans[i].seconds << "," << scans[i].points << "," << scans[i].keypoints << "\n";
  if (!f.flush()) throw FileError(path, "", "cannot write");
}

// The same percentiles as `robicp map`'s summary line.
void print_summary(const std::vector<KissScan>& scans, const std::string& name) {
  std::vector<double> ms;
  for (const auto& s : scans) ms.push_back(1e3 * s.seconds);
  std::sort(ms.begin(), ms.end());
  std::printf("%zu scans of %s; per scan: median %.1f ms, 95th percentile %.1f ms\n", ms.size(), name.c_str(),
              ms[ms.size() / 2], ms[std::min(ms.size() - 1, ms.size() * 95 / 100)]);
}

void run(const Args& a) {
  const auto seq = mapping::open_sequence(a.sequence, a.seed);
  const int n = a.scans > 0 ? std::min(a.scans, seq->size()) : seq->size();
  if (n < 1) throw Error(a.sequence + ": no scan");
  PointCloud scan = seq->scan(0);
  const kiss_icp::pipeline::KISSConfig config = kiss_config(a.kiss, scan);
  std::printf("KISS-ICP: max_range %.1f m, min_range %.1f m, voxel_size %.2f m, threads %d, deskew %s\n", config.max_range,
              config.min_range, config.voxel_size, config.max_num_threads, a.kiss.deskew ? "azimuth" : "off");
  KissOdometry odometry(config, a.kiss.deskew, seq->pose(0));
  std::vector<KissScan> scans;
  std::vector<Eigen::Isometry3d> est, truth;
  for (int i = 0; i < n; ++i) {
    if (i > 0) scan = seq->scan(i);
    scans.push_back(odometry.add(scan));
    est.push_back(scans.back().pose);
    truth.push_back(seq->pose(i));
  }
  std::filesystem::create_directories(a.out);
  write_tum(a.out + "/trajectory.tum", est);
  write_tum(a.out + "/ground_truth.tum", truth);
  write_scans(a.out + "/scans.csv", scans);
  print_summary(scans, seq->name());
  if (n >= 2) mapping::print_trajectory_error("against the sequence's ground truth", mapping::evaluate(est, truth));
  std::printf("wrote %s/{trajectory.tum, ground_truth.tum, scans.csv}\n", a.out.c_str());
}

}  // namespace
}  // namespace robicp::peers

int main(int argc, char** argv) {
  robicp::peers::Args a;
  CLI::App app("KISS-ICP's odometry along a robicp mapping sequence, written like `robicp map`'s run");
  app.add_option("--sequence", a.sequence, "what robicp map reads: sim:route, eth:DIR, kitti:DIR, list:POSEFILE")->required();
  app.add_option("--out,-o", a.out, "output folder")->capture_default_str();
  app.add_option("--scans", a.scans, "only the first N scans");
  app.add_option("--seed", a.seed, "the sequence's seed (sim:)")->capture_default_str();
  app.add_option("--threads,-j", a.kiss.threads, "KISS-ICP's max_num_threads (0: every core)")->capture_default_str();
  app.add_option("--max-range", a.kiss.max_range, "m (0: the first scan's farthest point, at most 100)")->capture_default_str();
  app.add_option("--min-range", a.kiss.min_range, "m")->capture_default_str();
  app.add_flag("--deskew", a.kiss.deskew, "deskew with per-point times from the azimuth");
  CLI11_PARSE(app, argc, argv);
  try {
    robicp::peers::run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kiss_map: %s\n", e.what());
    return 1;
  }
  return 0;
}
