// `robicp list`: every module with its parameters, defaults and documentation.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "robicp/pipeline/config.hpp"

namespace robicp::cli {

namespace {
void print_module(const ModuleSpec& m) {
  std::printf("  %s\n      %s\n", m.name.c_str(), m.doc.c_str());
  for (const auto& p : m.params)
    std::printf("      - %s (default %s; %s): %s\n", p.name.c_str(), p.default_value.c_str(), p.valid_text().c_str(),
                p.doc.c_str());
}

template <class R>
void print_stage(const char* title, const R& reg) {
  std::printf("%s:\n", title);
  for (const auto& m : reg.modules()) print_module(m);
  std::printf("\n");
}

// A table cell: a '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

void markdown_rows(const std::vector<ModuleSpec>& modules, const char* section) {
  for (const auto& m : modules) std::printf("| `%s` | `%s` | %s |\n", m.name.c_str(), section, cell(m.doc).c_str());
}

// One table of every module (README's "libpointmatcher compatibility" section holds this output).
void print_markdown() {
  const Registries& r = registries();
  std::printf("| module | YAML section | what it does |\n|---|---|---|\n");
  markdown_rows(r.data_filters.modules(), "readingDataPointsFilters, referenceDataPointsFilters");
  markdown_rows(r.matchers, "matcher");
  markdown_rows(r.outlier_filters.modules(), "outlierFilters");
  markdown_rows(r.error_minimizers.modules(), "errorMinimizer");
  markdown_rows(r.checkers.modules(), "transformationCheckers");
  markdown_rows(r.inspectors.modules(), "inspector");
  markdown_rows(r.loggers.modules(), "logger");
}
}  // namespace

void add_list_command(CLI::App& app) {
  auto show_default = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("list", "List every module with its parameters, defaults and documentation");
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--default-config", *show_default, "print the built-in default pipeline as YAML instead");
  cmd->add_flag("--markdown", *markdown, "print one markdown table of the modules (name, YAML section, one line)");
  cmd->callback([show_default, markdown] {
    if (*show_default) {
      std::printf("%s", default_config_yaml().c_str());
      return;
    }
    if (*markdown) {
      print_markdown();
      return;
    }
    const Registries& r = registries();
    print_stage("Data filters (readingDataPointsFilters, referenceDataPointsFilters)", r.data_filters);
    std::printf("Matchers (matcher):\n");
    for (const auto& m : r.matchers) print_module(m);
    std::printf("\n");
    print_stage("Outlier filters (outlierFilters; weights multiply)", r.outlier_filters);
    print_stage("Error minimizers (errorMinimizer)", r.error_minimizers);
    print_stage("Transformation checkers (transformationCheckers)", r.checkers);
    print_stage("Inspectors (inspector; no effect on the registration)", r.inspectors);
    print_stage("Loggers (logger; no effect on the registration)", r.loggers);
  });
}

}  // namespace robicp::cli
