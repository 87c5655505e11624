// `robicp export-kitti`: its options only; the writer is robicp_mapping's (mapping/export.hpp).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "robicp/mapping/export.hpp"
#include "robicp/mapping/sequence.hpp"

namespace robicp::cli {

namespace {
struct ExportOptions {
  std::string sequence, out;
  int scans = 0;
  std::uint64_t seed = 1;
  bool progress = true;
};
}  // namespace

void add_export_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export-kitti", "Write a sequence as a KITTI odometry folder (velodyne/*.bin, poses.txt, calib.txt)");
  cmd->add_option("sequence", o->sequence, "sim:route, sim:structured, sim:semi-structured, sim:unstructured, eth:DIR, kitti:DIR, list:POSEFILE")
      ->required();
  cmd->add_option("--out,-o", o->out, "folder to write")->required();
  cmd->add_option("--scans", o->scans, "only the first N scans (0: all)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of a simulated sequence")->capture_default_str();
  cmd->add_flag("!--no-progress", o->progress, "no progress bar");
  cmd->callback([o] {
    const int n = mapping::write_kitti_folder(*mapping::open_sequence(o->sequence, o->seed), o->out, o->scans, o->progress);
    std::printf("wrote %d scans of %s to %s/{velodyne/, poses.txt, calib.txt}\n", n, o->sequence.c_str(), o->out.c_str());
  });
}

}  // namespace robicp::cli
