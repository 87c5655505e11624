#include "robicp/pipeline/presets.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "robicp/error.hpp"

namespace robicp {

namespace {
// Shortest decimal text that reads back as exactly v ("0.8", not "0.80000000000000004").
std::string exact_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

PaperFilter robust(const std::string& fct, const std::string& scale, const std::string* tuning) {
  PaperFilter f{"RobustOutlierFilter", {{"robustFct", fct}, {"scaleEstimator", scale}}, ""};
  if (tuning) {
    f.params["tuning"] = *tuning;
    f.parameter = "tuning";
  }
  return f;
}
}  // namespace

const std::vector<std::string>& paper_filter_names() {
  static const std::vector<std::string> names = {"L2",         "L1",         "Huber MAD",  "Cauchy",  "Cauchy MAD",
                                                 "Cauchy Berg", "SC MAD",     "GM MAD",     "Welsch MAD",
                                                 "Tukey MAD",  "Student",    "Max. Dist.", "Trim",    "Var. Trim."};
  return names;
}

PaperFilter paper_filter(const std::string& name, double parameter) {
  const std::string p = exact_text(parameter);
  if (name == "L2") return {"NullOutlierFilter", {}, ""};
  if (name == "L1") return robust("L1", "none", nullptr);
  if (name == "Huber MAD") return robust("huber", "mad", &p);
  if (name == "Cauchy") return robust("cauchy", "none", &p);
  if (name == "Cauchy MAD") return robust("cauchy", "mad", &p);
  if (name == "Cauchy Berg") return robust("cauchy", "berg", &p);
  if (name == "SC MAD") return robust("sc", "mad", &p);
  if (name == "GM MAD") return robust("gm", "mad", &p);
  if (name == "Welsch MAD") return robust("welsch", "mad", &p);
  if (name == "Tukey MAD") return robust("tukey", "mad", &p);
  if (name == "Student") return robust("student", "none", &p);
  if (name == "Max. Dist.") return {"MaxDistOutlierFilter", {{"maxDist", p}}, "maxDist"};
  if (name == "Trim") return {"TrimmedDistOutlierFilter", {{"ratio", p}}, "ratio"};
  if (name == "Var. Trim.")
    return {"VarTrimmedDistOutlierFilter", {{"minRatio", "0.4"}, {"maxRatio", "1"}, {"lambda", p}}, "lambda"};
  if (name == "Median") return {"TrimmedDistOutlierFilter", {{"ratio", "0.5"}}, ""};
  std::string valid;
  for (const auto& n : paper_filter_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw ConfigError("unknown paper outlier filter '" + name + "'; valid: " + valid + ", Median");
}

double paper_parameter(const std::string& name) {
  static const std::map<std::string, double> all = {  // Table III, "All" column
      {"Huber MAD", 0.33}, {"Cauchy", 0.20},  {"Cauchy MAD", 0.80}, {"Cauchy Berg", 0.01},
      {"SC MAD", 1.00},    {"GM MAD", 4.52},  {"Welsch MAD", 1.59}, {"Tukey MAD", 3.18},
      {"Student", 0.16},   {"Max. Dist.", 0.40}, {"Trim", 0.68},  {"Var. Trim.", 1.91}};
  const auto it = all.find(name);
  return it == all.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

}  // namespace robicp
