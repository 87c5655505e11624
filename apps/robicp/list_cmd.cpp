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
}  // namespace

void add_list_command(CLI::App& app) {
  auto show_default = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("list", "List every module with its parameters, defaults and documentation");
  cmd->add_flag("--default-config", *show_default, "print the built-in default pipeline as YAML instead");
  cmd->callback([show_default] {
    if (*show_default) {
      std::printf("%s", default_config_yaml().c_str());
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
  });
}

}  // namespace robicp::cli
