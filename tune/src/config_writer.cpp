#include "robicp/tune/config_writer.hpp"

#include <fstream>
#include <sstream>

#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/support/gnuplot.hpp"

namespace robicp::tune {

namespace {
// "outlierFilters:\n  - Module: {a: 1, b: 2}\n" (libpointmatcher's layout).
std::string outlier_block(const std::string& filter, double parameter) {
  const PaperFilter f = paper_filter(filter, parameter);
  std::string params;
  for (const auto& [k, v] : f.params) params += (params.empty() ? "" : ", ") + k + ": " + v;
  return "outlierFilters:\n  - " + f.module + (params.empty() ? "\n" : ": {" + params + "}\n");
}

bool continues_block(const std::string& line) {
  return line.empty() || line[0] == ' ' || line[0] == '\t' || line[0] == '-' || line[0] == '#';
}
}  // namespace

std::string config_with_filter(const std::string& base_yaml, const std::string& filter, double parameter) {
  std::istringstream in(base_yaml);
  std::string out, line;
  bool replaced = false, skipping = false;
  while (std::getline(in, line)) {
    if (skipping && continues_block(line)) continue;
    skipping = false;
    if (line.rfind("outlierFilters:", 0) == 0) {
      out += outlier_block(filter, parameter);
      replaced = skipping = true;
      continue;
    }
    out += line + "\n";
  }
  if (!replaced) out += outlier_block(filter, parameter);
  parse_pipeline(out, "<" + filter + " config>");  // throws ConfigError if it does not load
  return out;
}

std::string base_config_text(const std::string& path) {
  if (path.empty()) {  // without its opening comment, which names its Cauchy MAD outlier filter
    const std::string& yaml = default_config_yaml();
    std::size_t start = 0;
    while (start < yaml.size() && yaml[start] == '#') start = yaml.find('\n', start) + 1;
    return yaml.substr(start);
  }
  std::ifstream f(path);
  if (!f) throw FileError(path, "", "cannot read the base config");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_config(const std::string& path, const std::string& yaml, const std::string& comment) {
  std::string header, line;
  std::istringstream c(comment);
  while (std::getline(c, line)) header += "# " + line + "\n";
  write_text(path, header + yaml);
}

}  // namespace robicp::tune
