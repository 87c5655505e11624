// The inspectors and loggers of libpointmatcher configs, as robicp's timing output and report log.
#include "robicp/pipeline/reporting.hpp"

namespace robicp {

namespace {
std::vector<ParamSpec> inspector_params() {
  return {string_param("baseFileName", "", "stage times also written as CSV to BASE-times.csv (empty: none)"),
          bool_param("dumpPerfOnExit", false, "stage times also printed on stderr"),
          bool_param("dumpStats", false, "stage times also printed on stderr")};
}

std::unique_ptr<Inspection> performance(const Params& p) {
  auto i = std::make_unique<Inspection>();
  i->module = p.module();
  if (!p.get_string("baseFileName").empty()) i->stats_file = p.get_string("baseFileName") + "-times.csv";
  i->times_to_stderr = p.get_bool("dumpPerfOnExit") || p.get_bool("dumpStats");
  return i;
}

std::unique_ptr<Inspection> vtk_files(const Params& p) {
  auto i = performance(p);
  i->stats_file.clear();  // the VTK inspector's baseFileName names VTK files, not the times
  i->dumps_iterations = p.get_bool("dumpIterationInfo") || p.get_bool("dumpDataLinks") ||
                        p.get_bool("dumpReading") || p.get_bool("dumpReference");
  return i;
}
}  // namespace

void register_inspectors(Registry<Inspection>& registry) {
  registry.add({"NullInspector", "No inspection (robicp register prints its stage times in any case)", {}},
               [](const Params&) { return std::make_unique<Inspection>(); });
  registry.add({"PerformanceInspector", "Stage times: printed by robicp register, optionally on stderr and as CSV",
                inspector_params()},
               performance);
  std::vector<ParamSpec> vtk = inspector_params();
  vtk[0] = string_param("baseFileName", "point-matcher-output", "accepted; robicp writes no per-iteration VTK files");
  for (const char* name : {"dumpIterationInfo", "dumpDataLinks", "dumpReading", "dumpReference", "writeBinary"})
    vtk.push_back(bool_param(name, false, "accepted; robicp writes no per-iteration files (use --aligned)"));
  vtk.push_back(int_param("precision", 7, "accepted; no files are written", 1, 17));
  registry.add({"VTKFileInspector", "Accepted for libpointmatcher configs: stage times as PerformanceInspector, no VTK dumps",
                vtk},
               vtk_files);
}

void register_loggers(Registry<Logging>& registry) {
  registry.add({"NullLogger", "No log beyond robicp register's report", {}},
               [](const Params&) { return std::make_unique<Logging>(); });
  registry.add({"FileLogger", "robicp register's report also appended to files",
                {string_param("infoFileName", "", "the report's lines also appended here (empty: stdout only)"),
                 string_param("warningFileName", "", "warnings and failures also appended here (empty: stderr only)"),
                 bool_param("displayLocation", false, "accepted; robicp's lines carry no source location")}},
               [](const Params& p) {
                 auto l = std::make_unique<Logging>();
                 l->module = p.module();
                 l->info_file = p.get_string("infoFileName");
                 l->warning_file = p.get_string("warningFileName");
                 return l;
               });
}

}  // namespace robicp
