#pragma once
// best.yaml / robust.yaml: the base pipeline YAML (the user's --config, or the paper's Table II) with its
// outlierFilters set to one paper filter, in libpointmatcher's module and parameter names, so that
// `robicp register --config`, `robicp map --config` and Pipeline.from_yaml load it as is.
#include <string>

namespace robicp::tune {

// `base_yaml` with its top-level outlierFilters block (the key's line and the indented or "- " lines under
// it) replaced by `filter` at `parameter` (NaN for L1, L2); appended when the base has none. The rest of the
// text, comments included, is kept. Throws ConfigError if the result does not load.
std::string config_with_filter(const std::string& base_yaml, const std::string& filter, double parameter);

// The base YAML: the file's text, or the built-in Table II config for "".
std::string base_config_text(const std::string& path);

// Writes the config with a comment header (`comment` lines, "# " prepended) to `path`; throws naming it.
void write_config(const std::string& path, const std::string& yaml, const std::string& comment);

}  // namespace robicp::tune
