// `robicp register`: align a reading onto a reference and print the transform.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/memory.hpp"
#include "robicp/util/transform_file.hpp"
#include "robicp/view/page.hpp"

namespace robicp::cli {

namespace {
struct RegisterOptions {
  std::string reference, reading, initial, output, aligned, view;
  std::vector<std::string> configs;
  std::uint64_t seed = 1;
  Index view_points = 200000;
  int view_size = 360;
  int threads = 0;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The command's steps before the registration (loading the pipeline, reading both clouds), then its stages.
struct CommandTimes {
  double load_pipeline = 0, read_clouds = 0;
  StageTimes stages;
};

std::string times_line(const CommandTimes& c) {
  const StageTimes& t = c.stages;
  char buf[500];
  std::snprintf(buf, sizeof buf,
                "time (ms): pipeline %.1f, reading clouds %.1f, filter reading %.1f, filter reference %.1f, "
                "kd-tree %.1f, matching %.1f, outliers %.1f, minimization %.1f, checking %.2f, total %.1f\n",
                1e3 * c.load_pipeline, 1e3 * c.read_clouds, 1e3 * t.filter_reading, 1e3 * t.filter_reference,
                1e3 * t.kdtree, 1e3 * t.matching, 1e3 * t.outliers, 1e3 * t.minimization, 1e3 * t.checking,
                1e3 * t.total);
  return buf;
}

std::string covariance_text(const Matrix6d& C) {
  std::string out = "covariance (rx ry rz [rad], tx ty tz [m]; left perturbation in the reference frame):\n";
  char row[100];
  for (int r = 0; r < 6; ++r) {
    std::snprintf(row, sizeof row, "%11.3e %11.3e %11.3e %11.3e %11.3e %11.3e\n", C(r, 0), C(r, 1), C(r, 2),
                  C(r, 3), C(r, 4), C(r, 5));
    out += row;
  }
  return out;
}

void write_times_csv(const std::string& path, const StageTimes& t) {
  std::ofstream out(path);
  out << "stage,seconds\nfilter_reading," << t.filter_reading << "\nfilter_reference," << t.filter_reference
      << "\nkdtree," << t.kdtree << "\nmatching," << t.matching << "\noutliers," << t.outliers << "\nminimization,"
      << t.minimization << "\nchecking," << t.checking << "\ntotal," << t.total << "\n";
  if (!out) std::fprintf(stderr, "warning: cannot write %s\n", path.c_str());
}

void append_to(const std::string& path, const std::string& text) {
  if (path.empty() || text.empty()) return;
  std::ofstream out(path, std::ios::app);
  out << text;
}

// The report: transform, status, warnings, counts and times. Returns (report, warnings).
std::pair<std::string, std::string> report(const Result& r, const CommandTimes& times) {
  std::ostringstream out, warn;
  out << "transform (reading -> reference):\n" << format_transform(r.matrix());
  if (r.scale != 1) out << "scale: " << std::setprecision(9) << r.scale << " (the 4x4 is [scale R | t])\n";
  if (r.covariance) out << covariance_text(*r.covariance);
  out << "status: " << to_string(r.status) << " after " << r.iterations << " iterations"
      << (r.message.empty() ? "" : " (" + r.message + ")") << "\n";
  if (r.refined_at > 0) out << "coarse-to-fine scale refined after iteration " << r.refined_at << "\n";
  if (r.degenerate) warn << "WARNING: under-constrained problem: " << r.message << "\n";
  if (!r.ok()) warn << "registration failed: " << r.message << "\n";
  char counts[200];
  std::snprintf(counts, sizeof counts, "points after filters: reading %ld, reference %ld; inlier ratio %.3f\n",
                static_cast<long>(r.reading_points), static_cast<long>(r.reference_points), r.inlier_ratio);
  return {out.str() + (r.degenerate ? warn.str() : "") + counts + times_line(times), warn.str()};
}

// The config's inspector: and logger: (libpointmatcher's), as copies of the report and the times.
void inspect_and_log(const Pipeline& p, const CommandTimes& times, const std::string& text,
                     const std::string& warnings) {
  if (p.inspection.times_to_stderr) std::fputs(times_line(times).c_str(), stderr);
  if (!p.inspection.stats_file.empty()) write_times_csv(p.inspection.stats_file, times.stages);
  if (p.inspection.dumps_iterations)
    std::fputs("note: VTKFileInspector: robicp writes no per-iteration VTK files (use --aligned)\n", stderr);
  append_to(p.logging.info_file, text);
  append_to(p.logging.warning_file, warnings);
}

void write_outputs(const RegisterOptions& o, const PointCloud& reading, const Result& r) {
  if (!o.output.empty()) write_transform(o.output, r.matrix());
  if (o.aligned.empty()) return;
  PointCloud moved = reading;
  if (r.scale != 1) moved.points *= static_cast<float>(r.scale);  // p -> transform (scale p)
  moved.transform(r.transform);
  write_cloud(o.aligned, moved);
}

// One registration with `config` ("" = the default); prints its report, traces it when a view is asked for.
int run_config(const RegisterOptions& o, const std::string& config, const PointCloud& reference,
               const PointCloud& reading, double read_seconds, std::vector<view::TracedRun>& traced) {
  const Clock::time_point t0 = Clock::now();
  Icp icp(config.empty() ? default_pipeline() : load_pipeline(config));
  icp.set_threads(o.threads);
  const double pipeline_seconds = seconds_since(t0);
  const Eigen::Isometry3d initial = o.initial.empty() ? Eigen::Isometry3d::Identity() : read_transform(o.initial);
  view::TracedRun run{config.empty() ? "default" : config, {}, {}, initial};
  const IterationObserver observer = run.trace.observer();
  run.result = icp(reading, reference, initial, o.seed, o.view.empty() ? nullptr : &observer);
  const Result& r = run.result;
  const CommandTimes times{pipeline_seconds, read_seconds, r.times};
  const auto [text, warnings] = report(r, times);
  if (o.configs.size() > 1) std::printf("== %s ==\n", run.name.c_str());
  std::fputs(text.c_str(), stdout);
  inspect_and_log(icp.pipeline(), times, text, warnings);
  if (traced.empty()) write_outputs(o, reading, r);  // --output and --aligned: the first config's
  if (!o.view.empty()) traced.push_back(std::move(run));
  return r.ok() ? 0 : 2;
}

int run(const RegisterOptions& o) {
  share_main_heap_between_threads();
  const Clock::time_point t1 = Clock::now();
  // The two files at once where there are two threads (a failure of either is rethrown here).
  const bool two_threads = o.threads > 1 || (o.threads <= 0 && std::thread::hardware_concurrency() > 1);
  std::future<PointCloud> reference_read =
      std::async(two_threads ? std::launch::async : std::launch::deferred, read_cloud, o.reference);
  const PointCloud reading = read_cloud(o.reading);
  const PointCloud reference = reference_read.get();
  const double read_seconds = seconds_since(t1);
  std::vector<view::TracedRun> traced;
  int rc = 0;
  for (const std::string& config : o.configs.empty() ? std::vector<std::string>{""} : o.configs)
    rc = std::max(rc, run_config(o, config, reference, reading, read_seconds, traced));
  if (!o.view.empty())
    std::fputs(view::write_views(o.view, reference.points, traced, {o.view_points, ""}, o.view_size).c_str(), stderr);
  return rc;
}
}  // namespace

void add_register_command(CLI::App& app) {
  auto opt = std::make_shared<RegisterOptions>();
  CLI::App* cmd = app.add_subcommand("register", "Register a reading cloud onto a reference cloud (prints the 4x4 transform)");
  cmd->add_option("--reference,-r", opt->reference, "reference cloud (.ply .pcd .vtk .csv .bin .xyz)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--reading,-p", opt->reading, "reading cloud, moved onto the reference")->required()->check(CLI::ExistingFile);
  cmd->add_option("--config,-c", opt->configs, "YAML pipeline (libpointmatcher names); default: the paper's Table II with Cauchy MAD; repeatable: one registration each, compared by --view")->check(CLI::ExistingFile);
  cmd->add_option("--initial,-i", opt->initial, "initial transform reading -> reference (4x4 text)")->check(CLI::ExistingFile);
  cmd->add_option("--output,-o", opt->output, "write the final 4x4 transform here (of the first --config)");
  cmd->add_option("--aligned,-a", opt->aligned, "write the reading moved by the final transform here (of the first --config)");
  cmd->add_option("--view", opt->view, "write DIR/registration.png (top and side views, points coloured by weight) and DIR/view.html (3D, per iteration)");
  cmd->add_option("--view-points", opt->view_points, "points in view.html, all clouds together")->capture_default_str();
  cmd->add_option("--view-size", opt->view_size, "pixels of a panel of registration.png")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "seed of the random data filters")->capture_default_str();
  cmd->add_option("-j,--threads", opt->threads, "threads (0: every core); the result is the same for any count")
      ->capture_default_str();
  cmd->callback([opt] {
    const int rc = run(*opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robicp::cli
