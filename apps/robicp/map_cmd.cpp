// `robicp map`, `map-eval`, `map-plot`: their options only; the mapping run, its evaluation against a reference
// trajectory and the plot of several runs (the paper's Fig. 4) are robicp_mapping's (mapping/).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "commands.hpp"
#include "robicp/error.hpp"
#include "robicp/mapping/plot.hpp"
#include "robicp/mapping/run.hpp"
#include "robicp/util/memory.hpp"
#include "robicp/view/page.hpp"

namespace robicp::cli {

namespace {
struct MapView {
  std::string dir;
  int scan = 1;
  Index points = 200000;
};

// `map --view DIR`: the chosen scan's registration onto the map as it was, as `register --view` draws one.
void write_map_view(const MapView& v, const std::optional<mapping::TracedScan>& traced) {
  if (!traced) throw Error("--view-scan " + std::to_string(v.scan) + ": that scan was not registered onto a map");
  const view::TracedRun run{"scan " + std::to_string(traced->index), traced->trace, traced->result, traced->prior};
  std::fputs(view::write_views(v.dir, traced->map_points, {run}, {v.points, ""}).c_str(), stderr);
}
}  // namespace

void add_map_commands(CLI::App& app) {
  auto o = std::make_shared<mapping::MapOptions>();
  auto v = std::make_shared<MapView>();
  CLI::App* map = app.add_subcommand("map", "Scan-to-map ICP mapping along a sequence with a moving-window map");
  map->add_option("--sequence", o->sequence, "sim:route, sim:structured, sim:semi-structured, sim:unstructured (drives), eth:DIR, kitti:DIR (velodyne/, poses.txt, calib.txt), list:POSEFILE")->required();
  map->add_option("--preset", o->preset, "paper (the paper's pipeline) or odometry (streaming: voxel grid, adaptive gate, deskewing)")
      ->capture_default_str()->check(CLI::IsMember({"paper", "odometry"}));
  map->add_option("--config", o->config, "pipeline YAML (default: the preset's; paper: Table II's stages with Cauchy MAD 0.8, the reading thinned to 30 % first)")->check(CLI::ExistingFile);
  map->add_option("--filter", o->filter, "outlier filter of the paper instead of the config's (e.g. \"Var. Trim.\")");
  map->add_option("--param", o->parameter, "its parameter (k, lambda, ratio, distance)")->capture_default_str();
  map->add_option("--window", o->mapper.window.scans, "keep the last N scans in the map (0: no limit)")->capture_default_str();
  map->add_option("--window-distance", o->mapper.window.distance, "and only those within this distance (m; 0: off)")->capture_default_str();
  map->add_option("--max-density", o->mapper.window.max_density, "map points per m^3 (random decimation; the odometry preset's default: 250)")->capture_default_str();
  map->add_option("--map-search", o->mapper.search, "how registrations search the map: auto (kdtree up to 100 k map points, then voxels), kdtree (built per scan) or voxels (the map's own); default auto")
      ->transform(CLI::CheckedTransformer(std::map<std::string, mapping::MapSearch>{{"auto", mapping::MapSearch::Auto}, {"kdtree", mapping::MapSearch::KdTree}, {"voxels", mapping::MapSearch::Voxels}}));
  map->add_flag("--offline", o->offline, "no window: every scan stays in the map (the paper's offline ground truth)");
  map->add_option("--odometry", o->odometry, "TUM poses of an odometry to take the prior from (default: constant velocity)")->check(CLI::ExistingFile);
  map->add_option("--scans", o->scans, "only the first N scans");
  map->add_option("--out,-o", o->out, "output folder")->capture_default_str();
  map->add_option("--label", o->label, "the run's name on the plot");
  map->add_option("--seed", o->seed, "seed of every random choice")->capture_default_str();
  o->mapper.threads = 0;  // every core, unless -j says
  map->add_option("-j,--threads", o->mapper.threads, "threads of each scan's registration (0: every core); the same map for any count")
      ->capture_default_str();
  map->add_flag("!--no-progress", o->progress, "no progress bar");
  map->add_option("--view", v->dir, "write DIR/registration.png and DIR/view.html of one scan's registration onto the map");
  map->add_option("--view-scan", v->scan, "the scan --view shows (0-based; scan 0 starts the map)")->capture_default_str();
  map->add_option("--view-points", v->points, "points in view.html, all clouds together")->capture_default_str();
  map->callback([o, v, map] {
    share_main_heap_between_threads();
    o->density_given = map->count("--max-density") > 0;
    if (!v->dir.empty()) o->mapper.trace_scan = v->scan;
    const std::optional<mapping::TracedScan> traced = mapping::run_map(*o);
    if (!v->dir.empty()) write_map_view(*v, traced);
  });

  auto e = std::make_shared<std::pair<std::string, std::string>>();
  auto seg = std::make_shared<double>(10);
  CLI::App* ev = app.add_subcommand("map-eval", "End-point, relative pose error and KITTI metric of a trajectory against a reference (TUM files)");
  ev->add_option("trajectory", e->first, "estimated trajectory (TUM)")->required()->check(CLI::ExistingFile);
  ev->add_option("reference", e->second, "reference trajectory (TUM), same scans")->required()->check(CLI::ExistingFile);
  ev->add_option("--segment", *seg, "segment length of the relative error (m)")->capture_default_str();
  ev->callback([e, seg] {
    mapping::print_trajectory_error(e->first.c_str(), mapping::evaluate(mapping::read_trajectory(e->first), mapping::read_trajectory(e->second), *seg));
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
      const std::string label = eq == std::string::npos ? std::filesystem::path(t).stem().string() : t.substr(0, eq);
      runs.push_back({label, mapping::read_trajectory(eq == std::string::npos ? t : t.substr(eq + 1))});
    }
    std::unique_ptr<mapping::Run> ref;
    if (!std::get<1>(*p).empty()) ref = std::make_unique<mapping::Run>(mapping::Run{"reference", mapping::read_trajectory(std::get<1>(*p))});
    mapping::plot_trajectories(std::get<2>(*p), runs, ref.get(), std::get<3>(*p));
    std::printf("wrote %s\n", std::get<2>(*p).c_str());
  });
}

}  // namespace robicp::cli
