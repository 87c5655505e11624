#pragma once
// Each sub-command adds itself to the app; main() only dispatches.
#include <CLI/CLI.hpp>

namespace robicp::cli {
void add_register_command(CLI::App& app);
void add_list_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_report_command(CLI::App& app);
// `tune`: the study on the user's own scans within a budget, ending in configs to use.
void add_tune_command(CLI::App& app);
// `study slurm|status|merge`, added under `study`.
void add_cluster_commands(CLI::App& study);
// `map`, `map-eval`, `map-plot`.
void add_map_commands(CLI::App& app);
// `export-kitti`: any sequence as a KITTI odometry folder.
void add_export_command(CLI::App& app);
// `demo`: the simulated first run, nothing needed from outside the repository.
void add_demo_command(CLI::App& app);
}  // namespace robicp::cli
