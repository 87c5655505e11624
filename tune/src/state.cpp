#include "robicp/tune/state.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "robicp/error.hpp"
#include "robicp/support/gnuplot.hpp"

namespace robicp::tune {

State::State(std::string path) : path_(std::move(path)) {
  std::ifstream in(path_);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos) throw FileError(path_, "line " + std::to_string(n), "expected 'key: value'");
    values_[line.substr(0, colon)] = line.substr(colon + 2);
  }
}

const std::string& State::get(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw FileError(path_, "", "no '" + key + "'");
  return it->second;
}

void State::set(const std::string& key, const std::string& value) {
  values_[key] = value;
  std::string text;
  for (const auto& [k, v] : values_) text += k + ": " + v + "\n";
  write_text(path_, text);
}

std::string configs_text(const std::vector<study::FilterConfig>& configs) {
  std::string s;
  char buf[40];
  for (const auto& c : configs) {
    std::snprintf(buf, sizeof buf, "%.17g", c.parameter);
    s += (s.empty() ? "" : ";") + c.filter + "=" + buf;
  }
  return s;
}

std::vector<study::FilterConfig> parse_configs(const std::string& text) {
  std::vector<study::FilterConfig> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ';');) {
    const auto eq = item.rfind('=');
    if (eq == std::string::npos) throw Error("bad configuration '" + item + "' in the tune state");
    out.push_back({item.substr(0, eq), std::strtod(item.c_str() + eq + 1, nullptr)});
  }
  return out;
}

}  // namespace robicp::tune
