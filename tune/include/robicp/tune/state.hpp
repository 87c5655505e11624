#pragma once
// What a tune decided, kept in OUT/tune-state.txt ("key: value" lines) so that a resumed run replays the
// same stages (pairs, perturbations, refined grid, consensus references) instead of deciding anew.
#include <map>
#include <string>
#include <vector>

#include "robicp/study/grid.hpp"

namespace robicp::tune {

class State {
 public:
  // Reads `path` if it exists (an empty state otherwise); throws naming the file and line if malformed.
  explicit State(std::string path);
  bool has(const std::string& key) const { return values_.count(key) > 0; }
  const std::string& get(const std::string& key) const;  // throws naming the key if absent
  // Sets and writes the whole file at once.
  void set(const std::string& key, const std::string& value);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, std::string> values_;
};

// Configurations as one line: "Cauchy MAD=0.8;L1=nan;..." (17 significant digits) and back.
std::string configs_text(const std::vector<study::FilterConfig>& configs);
std::vector<study::FilterConfig> parse_configs(const std::string& text);

}  // namespace robicp::tune
