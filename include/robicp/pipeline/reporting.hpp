#pragma once
// libpointmatcher's `inspector:` and `logger:` sections, mapped to robicp's own outputs: the stage times that
// `robicp register` prints and the lines of its report. Neither changes a registration.
#include <string>

#include "robicp/registry.hpp"

namespace robicp {

// What the `inspector:` entry asks for.
struct Inspection {
  std::string module = "NullInspector";
  std::string stats_file;      // PerformanceInspector baseFileName: the stage times also as CSV here ("" none)
  bool times_to_stderr = false;  // PerformanceInspector dumpPerfOnExit / dumpStats: the times line on stderr too
  bool dumps_iterations = false;  // VTKFileInspector asked for per-iteration files, which robicp does not write
};

// What the `logger:` entry asks for.
struct Logging {
  std::string module = "NullLogger";
  std::string info_file;     // FileLogger infoFileName: the report's lines also here ("" none)
  std::string warning_file;  // FileLogger warningFileName: warnings and failures also here ("" none)
};

// NullInspector, PerformanceInspector, VTKFileInspector / NullLogger, FileLogger, with libpointmatcher's
// parameters and defaults.
void register_inspectors(Registry<Inspection>& registry);
void register_loggers(Registry<Logging>& registry);

}  // namespace robicp
