// `robicp register`: align a reading onto a reference and print the transform.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/transform_file.hpp"

namespace robicp::cli {

namespace {
struct RegisterOptions {
  std::string reference, reading, config, initial, output, aligned;
  std::uint64_t seed = 1;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The registration's stages, after the pipeline's loading and the reading of both clouds.
void print_times(const StageTimes& t, double load_pipeline, double read_clouds) {
  std::printf("time (ms): pipeline %.1f, reading clouds %.1f, filter reading %.1f, filter reference %.1f, "
              "kd-tree %.1f, matching %.1f, outliers %.1f, minimization %.1f, checking %.2f, total %.1f\n",
              1e3 * load_pipeline, 1e3 * read_clouds, 1e3 * t.filter_reading, 1e3 * t.filter_reference,
              1e3 * t.kdtree, 1e3 * t.matching, 1e3 * t.outliers,
              1e3 * t.minimization, 1e3 * t.checking, 1e3 * t.total);
}

void print_covariance(const Matrix6d& C) {
  std::printf("covariance (rx ry rz [rad], tx ty tz [m]; left perturbation in the reference frame):\n");
  for (int r = 0; r < 6; ++r)
    std::printf("%11.3e %11.3e %11.3e %11.3e %11.3e %11.3e\n", C(r, 0), C(r, 1), C(r, 2), C(r, 3), C(r, 4), C(r, 5));
}

int run(const RegisterOptions& o) {
  const Clock::time_point t0 = Clock::now();
  const Icp icp(o.config.empty() ? default_pipeline() : load_pipeline(o.config));
  const double pipeline_seconds = seconds_since(t0);
  const Clock::time_point t1 = Clock::now();
  const PointCloud reference = read_cloud(o.reference);
  const PointCloud reading = read_cloud(o.reading);
  const double read_seconds = seconds_since(t1);
  const Eigen::Isometry3d initial = o.initial.empty() ? Eigen::Isometry3d::Identity() : read_transform(o.initial);
  const Result r = icp(reading, reference, initial, o.seed);

  std::printf("transform (reading -> reference):\n%s", format_transform(r.matrix()).c_str());
  if (r.scale != 1) std::printf("scale: %.9g (the 4x4 is [scale R | t])\n", r.scale);
  if (r.covariance) print_covariance(*r.covariance);
  std::printf("status: %s after %d iterations%s%s\n", to_string(r.status), r.iterations,
              r.message.empty() ? "" : " (", r.message.empty() ? "" : (r.message + ")").c_str());
  if (r.refined_at > 0) std::printf("coarse-to-fine scale refined after iteration %d\n", r.refined_at);
  if (r.degenerate) std::printf("WARNING: under-constrained problem: %s\n", r.message.c_str());
  std::printf("points after filters: reading %ld, reference %ld; inlier ratio %.3f\n",
              static_cast<long>(r.reading_points), static_cast<long>(r.reference_points), r.inlier_ratio);
  print_times(r.times, pipeline_seconds, read_seconds);
  if (!o.output.empty()) write_transform(o.output, r.matrix());
  if (!o.aligned.empty()) {
    PointCloud moved = reading;
    if (r.scale != 1) moved.points *= static_cast<float>(r.scale);  // p -> transform (scale p)
    moved.transform(r.transform);
    write_cloud(o.aligned, moved);
  }
  return r.ok() ? 0 : 2;
}
}  // namespace

void add_register_command(CLI::App& app) {
  auto opt = std::make_shared<RegisterOptions>();
  CLI::App* cmd = app.add_subcommand("register", "Register a reading cloud onto a reference cloud (prints the 4x4 transform)");
  cmd->add_option("--reference,-r", opt->reference, "reference cloud (.ply .pcd .vtk .csv .bin .xyz)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--reading,-p", opt->reading, "reading cloud, moved onto the reference")->required()->check(CLI::ExistingFile);
  cmd->add_option("--config,-c", opt->config, "YAML pipeline (libpointmatcher names); default: the paper's Table II with Cauchy MAD")->check(CLI::ExistingFile);
  cmd->add_option("--initial,-i", opt->initial, "initial transform reading -> reference (4x4 text)")->check(CLI::ExistingFile);
  cmd->add_option("--output,-o", opt->output, "write the final 4x4 transform here");
  cmd->add_option("--aligned,-a", opt->aligned, "write the reading moved by the final transform here");
  cmd->add_option("--seed", opt->seed, "seed of the random data filters")->capture_default_str();
  cmd->callback([opt] {
    const int rc = run(*opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace robicp::cli
