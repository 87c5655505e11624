// `robicp demo`: a first run that needs nothing outside the repository. Simulates a pair of lidar scans,
// registers it from one of the paper's perturbed starts with each of the 14 filters of Table III at its
// "All" parameter, prints the errors and draws the alignments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "robicp/datasets/perturbation.hpp"
#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/study/report/table.hpp"
#include "robicp/study/report/toy.hpp"
#include "robicp/support/gnuplot.hpp"
#include "robicp/util/random.hpp"

namespace robicp::cli {

namespace {
namespace report = study::report;

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr double kSliceLow = -0.6, kSliceHigh = 2.0;  // the top view's horizontal slice, m about the sensor

struct DemoOptions {
  std::string environment = "structured";
  std::uint64_t seed = 1;
  std::string out = "demo-out";
  int perturbation = 0;
  std::string gnuplot = "gnuplot";
};

struct DemoPair {
  std::string dataset;
  int reference_index = 0, reading_index = 0;
  PointCloud reference, reading;
  double overlap = 0;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();  // reading -> reference
};

struct DemoRow {
  std::string filter;
  double parameter = 0;  // NaN for L1 and L2
  Result result;
  double dt = 0, dtheta = 0;  // m, rad
};

study::Environment environment_of(const std::string& name) {
  static const std::map<std::string, study::Environment> known = {
      {"structured", study::Environment::Structured},
      {"semi-structured", study::Environment::SemiStructured},
      {"unstructured", study::Environment::Unstructured}};
  return known.at(name);  // the option's check admits these names only
}

// The simulator's ground-truth overlap, as its overlap matrix defines it: the fraction of the reading's points
// (every 8th) that the reference scanner sees.
double overlap_of(const study::SimulatedDataset& ds, int reference, const PointCloud& reading, int index) {
  PointCloud world = reading;
  world.transform(ds.pose(index));
  return study::sim::visible_fraction(ds.scene(), ds.pose(reference), ds.options().lidar, world.points, 8);
}

// The middle scan of the walk as the reference and the next one as the reading: consecutive scans, as the
// ETH sequences are taken.
DemoPair simulate_pair(const DemoOptions& o) {
  // Seeds as the study's "sim:" source and pair 0 of a plan have them (study/src/plan.cpp).
  const study::SimulatedDataset ds(environment_of(o.environment), derive_seed(o.seed, 0));
  DemoPair p;
  p.dataset = ds.name();
  p.reference_index = ds.size() / 2;
  p.reading_index = p.reference_index + 1;
  p.reference = ds.scan(p.reference_index);
  p.reading = ds.scan(p.reading_index);
  p.overlap = overlap_of(ds, p.reference_index, p.reading, p.reading_index);
  p.truth = ds.pose(p.reference_index).inverse() * ds.pose(p.reading_index);
  return p;
}

// The 14 registrations from one start, sharing the filtered clouds and the first iteration's matches.
std::vector<DemoRow> register_all(const DemoPair& pair, const Eigen::Isometry3d& initial, std::uint64_t seed,
                                  Index* reference_points, Index* reading_points) {
  const Pipeline base = default_pipeline();  // the paper's Table II
  const Icp prepare(base);
  const std::uint64_t pair_seed = derive_seed(seed, 5000);  // the study's seeds of pair 0's preprocessing
  const auto ref = prepare.prepare_reference(pair.reference, derive_seed(pair_seed, 1));
  const PointCloud reading = prepare.filter_reading(pair.reading, derive_seed(pair_seed, 2));
  const auto start = prepare.prepare_start(reading, *ref, initial);
  *reference_points = ref->cloud.size();
  *reading_points = reading.size();
  std::vector<DemoRow> rows;
  for (const std::string& name : paper_filter_names()) {
    DemoRow r;
    r.filter = name;
    r.parameter = paper_parameter(name);  // Table III, "All"
    const PaperFilter f = paper_filter(name, std::isnan(r.parameter) ? 1.0 : r.parameter);
    Pipeline p = base;
    p.outlier_filters = {registries().outlier_filters.create(f.module, f.params)};
    r.result = Icp(std::move(p)).align(reading, *ref, initial, start.get());
    r.dt = translation_error(pair.truth, r.result.transform);
    r.dtheta = rotation_error(pair.truth, r.result.transform);
    rows.push_back(std::move(r));
  }
  return rows;
}

// The row of smallest translation error, among all rows or (robust_only) all but L2.
const DemoRow& best_row(const std::vector<DemoRow>& rows, bool robust_only) {
  const DemoRow* best = nullptr;
  for (const DemoRow& r : rows)
    if (!(robust_only && r.filter == "L2") && (!best || r.dt < best->dt)) best = &r;
  return *best;
}

std::string parameter_text(double p) { return std::isnan(p) ? "-" : report::format_parameter(p); }

void print_table(const std::vector<DemoRow>& rows) {
  std::printf("\n%-12s %9s %12s %12s %10s  %-15s %7s\n", "filter", "parameter", "error (mm)", "error (deg)",
              "iterations", "status", "ms");
  for (const DemoRow& r : rows)
    std::printf("%-12s %9s %12.1f %12.3f %10d  %-15s %7.1f\n", r.filter.c_str(), parameter_text(r.parameter).c_str(),
                1e3 * r.dt, kDeg * r.dtheta, r.result.iterations, to_string(r.result.status),
                1e3 * r.result.times.total);
  const DemoRow& b = best_row(rows, false);
  std::printf("\nbest: %s (parameter %s): %.1f mm, %.3f deg\n", b.filter.c_str(), parameter_text(b.parameter).c_str(),
              1e3 * b.dt, kDeg * b.dtheta);
}

// Plan view (x y) of the points of `cloud` moved by `T` that lie in the horizontal slice, every `stride`-th.
std::string top_view(const PointCloud& cloud, const Eigen::Isometry3d& T, int stride) {
  std::ostringstream s;
  s.precision(4);
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  for (Index i = 0; i < cloud.size(); i += stride) {
    const Eigen::Vector3f p = R * cloud.points.col(i) + t;
    if (p.z() >= kSliceLow && p.z() <= kSliceHigh) s << p.x() << ' ' << p.y() << '\n';
  }
  return s.str() + "\n\n";
}

// Half the side of the square the top views show: the 95th percentile of the reference's reach, 5-20 m.
double view_radius(const PointCloud& reference) {
  std::vector<float> reach;
  for (Index i = 0; i < reference.size(); ++i) {
    const Eigen::Vector3f p = reference.points.col(i);
    if (p.z() >= kSliceLow && p.z() <= kSliceHigh) reach.push_back(std::max(std::abs(p.x()), std::abs(p.y())));
  }
  if (reach.empty()) return 10;
  std::nth_element(reach.begin(), reach.begin() + static_cast<long>(reach.size() * 95 / 100), reach.end());
  return std::clamp(std::ceil(reach[reach.size() * 95 / 100]), 5.0f, 20.0f);
}

// One bar per filter: index, "name", error (mm, floored for the log axis), colour (L2 red, best blue).
std::string error_bars(const std::vector<DemoRow>& rows, const std::string& best) {
  std::ostringstream s;
  for (size_t i = 0; i < rows.size(); ++i) {
    const int colour = rows[i].filter == "L2" ? 0xd62728 : rows[i].filter == best ? 0x1f77b4 : 0x9ab8d6;
    s << i << " \"" << rows[i].filter << "\" " << std::max(1e3 * rows[i].dt, 0.1) << ' ' << colour << '\n';
  }
  return s.str();
}

std::string panel_title(const std::string& what, double dt, double dtheta) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %.1f mm, %.3f° off", what.c_str(), 1e3 * dt, kDeg * dtheta);
  return buf;
}

// One top view: the reference slice (data block 0) in grey and a reading (block `block`) in `colour`.
std::string map_panel(double x0, const std::string& title, int block, const std::string& colour) {
  std::ostringstream s;
  s << "set origin " << x0 << ", 0.42\nset title " << quoted(title) << "\n"
    << "plot 'demo.dat' index 0 using 1:2 with points pt 7 ps 0.12 lc rgb '#a8a8a8' notitle, \\\n"
    << "     '' index " << block << " using 1:2 with points pt 7 ps 0.12 lc rgb '" << colour << "' notitle, \\\n"
    << "     NaN with points pt 7 ps 1.5 lc rgb '#a8a8a8' title 'reference', \\\n"
    << "     NaN with points pt 7 ps 1.5 lc rgb '" << colour << "' title 'reading'\n";
  return s.str();
}

// Three top views (start, L2, best robust filter) above a bar chart of the 14 translation errors.
std::string demo_script(const std::string& terminal, const std::string& title, double radius,
                        const std::vector<std::string>& titles, double min_mm) {
  std::ostringstream s;
  s << "set encoding utf8\nset terminal " << terminal << " size 1800,1300 font 'Sans,13'\nset output 'demo.png'\n"
    << "set multiplot title " << quoted(title) << " font ',17'\n"
    << "set size ratio -1 0.333, 0.54\nset xrange [" << -radius << ":" << radius << "]\nset yrange [" << -radius
    << ":" << radius << "]\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset key top left box opaque\nset grid\n"
    << map_panel(0.0, titles[0], 1, "#ff7f0e") << map_panel(0.333, titles[1], 2, "#d62728")
    << map_panel(0.666, titles[2], 3, "#1f77b4")
    << "set size noratio 1, 0.41\nset origin 0, 0.01\nunset xrange\nunset yrange\nset autoscale\nunset key\n"
    << "set title 'Translation error after registration, each filter at its Table III \"All\" parameter "
       "(log scale; red: L2, dark blue: the best)'\nset logscale y\nset xrange [-0.6:13.6]\nset yrange ["
    << std::pow(10.0, std::floor(std::log10(0.5 * min_mm))) << ":*]\nset grid ytics\nunset xlabel\n"
    << "set ylabel 'error (mm)'\nset xtics rotate by -25 nomirror\nset boxwidth 0.7\nset style fill solid 0.9 border -1\n"
    << "plot 'demo.dat' index 4 using 1:3:4:xtic(2) with boxes lc rgb variable, \\\n"
    << "     '' index 4 using 1:3:(sprintf('%.1f', $3)) with labels offset 0, 0.8 font ',11'\n"
    << "unset multiplot\n";
  return s.str();
}

const DemoRow& row_of(const std::vector<DemoRow>& rows, const std::string& filter) {
  return *std::find_if(rows.begin(), rows.end(), [&](const DemoRow& r) { return r.filter == filter; });
}

// Writes demo.dat, demo.gp and demo.png into the output folder; returns the PNG's path, or "" (saying why)
// when gnuplot cannot be run.
std::string write_picture(const DemoOptions& o, const DemoPair& pair, const Eigen::Isometry3d& initial,
                          const std::vector<DemoRow>& rows) {
  const Gnuplot g(o.gnuplot);
  try {
    g.check_available();
  } catch (const Error&) {
    std::printf("picture skipped: gnuplot ('%s') cannot be run; install it (e.g. apt-get install gnuplot-nox) for "
                "the picture\n", o.gnuplot.c_str());
    return "";
  }
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  if (!std::filesystem::create_directories(dir, ec) && ec) throw Error(o.out + ": cannot create the folder: " + ec.message());
  const DemoRow &l2 = row_of(rows, "L2"), &robust = best_row(rows, true);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  write_text((dir / "demo.dat").string(),
                     top_view(pair.reference, identity, 2) + top_view(pair.reading, initial, 2) +
                         top_view(pair.reading, l2.result.transform, 2) +
                         top_view(pair.reading, robust.result.transform, 2) +
                         error_bars(rows, best_row(rows, false).filter));
  const std::vector<std::string> titles = {
      panel_title("Start (perturbation " + std::to_string(o.perturbation) + ")", translation_error(pair.truth, initial),
                  rotation_error(pair.truth, initial)),
      panel_title("After L2", l2.dt, l2.dtheta),
      panel_title("After " + robust.filter + " at " + parameter_text(robust.parameter), robust.dt, robust.dtheta)};
  char title[200];
  std::snprintf(title, sizeof title, "robicp demo: %s (seed %llu), scan %d onto scan %d; top views of %.1f m below to %.1f m "
                "above the scanner", pair.dataset.c_str(), static_cast<unsigned long long>(o.seed), pair.reading_index,
                pair.reference_index, -kSliceLow, kSliceHigh);
  write_text((dir / "demo.gp").string(), demo_script(g.png_terminal(), title, view_radius(pair.reference), titles,
                                 std::max(1e3 * best_row(rows, false).dt, 0.1)));
  g.run((dir / "demo.gp").string());
  return (dir / "demo.png").string();
}

void run(const DemoOptions& o) {
  const DemoPair pair = simulate_pair(o);
  // The study's start of pair 0, perturbation K (Plan::initial): the paper's perturbation (Experiments section:
  // a translation in a 1 m ball, a rotation of 0-25 degrees).
  const std::uint64_t start_seed = derive_seed(derive_seed(o.seed, 1000), static_cast<std::uint64_t>(o.perturbation));
  const Eigen::Isometry3d initial = pair.truth * random_perturbation(start_seed, 1.0, 25.0);
  std::printf("robicp demo: %s (seed %llu), reading scan %d onto reference scan %d, overlap %.0f %%\n",
              pair.dataset.c_str(), static_cast<unsigned long long>(o.seed), pair.reading_index, pair.reference_index,
              100 * pair.overlap);
  std::printf("start: perturbation %d of the paper's (1 m ball, 0-25 deg): %.0f mm, %.2f deg off the truth\n",
              o.perturbation, 1e3 * translation_error(pair.truth, initial), kDeg * rotation_error(pair.truth, initial));
  Index reference_points = 0, reading_points = 0;
  const std::vector<DemoRow> rows = register_all(pair, initial, o.seed, &reference_points, &reading_points);
  std::printf("pipeline: the paper's Table II (robicp list --default-config) with each filter of Table III at its "
              "\"All\" parameter;\n          %ld reference and %ld reading points after its data filters\n",
              static_cast<long>(reference_points), static_cast<long>(reading_points));
  print_table(rows);
  std::fflush(stdout);
  const std::string png = write_picture(o, pair, initial, rows);
  if (!png.empty()) std::printf("picture: %s\n", png.c_str());
}
}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Simulate a lidar pair, register it with each of the 14 filters, print the errors, draw a picture");
  cmd->add_option("--environment,-e", o->environment, "simulated environment")
      ->check(CLI::IsMember({"structured", "semi-structured", "unstructured"}))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the environment, the scans and the start")->capture_default_str();
  cmd->add_option("--perturbation,-k", o->perturbation, "which of the study's perturbed starts (0, 1, ...)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--out,-o", o->out, "folder for demo.png (created), with its data and gnuplot script")
      ->capture_default_str();
  cmd->add_option("--gnuplot", o->gnuplot, "gnuplot executable")->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace robicp::cli
