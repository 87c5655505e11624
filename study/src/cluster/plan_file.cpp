#include "robicp/study/cluster/plan_file.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "robicp/error.hpp"

namespace robicp::study {

namespace {
constexpr int kFormat = 1;

// A required key, converted; the error names the file, the line of the map and the key.
template <class T>
T get(const YAML::Node& root, const char* key, const std::string& where) {
  const YAML::Node n = root[key];
  if (!n) throw FileError(where, "line " + std::to_string(root.Mark().line + 1), std::string("missing key '") + key + "'");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw FileError(where, "line " + std::to_string(n.Mark().line + 1), std::string("bad value for '") + key + "'");
  }
}
}  // namespace

std::string plan_yaml(const PlanFile& p) {
  const PlanOptions& o = p.options;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("robicp study plan: run with `robicp study run --plan FILE [--shard i]`");
  out << YAML::BeginMap;
  out << YAML::Key << "robicp_plan" << YAML::Value << kFormat;
  out << YAML::Key << "sources" << YAML::Value << YAML::Flow << o.sources;
  out << YAML::Key << "pairs" << YAML::Value << o.pairs;
  out << YAML::Key << "min_overlap" << YAML::Value << o.min_overlap;
  out << YAML::Key << "max_overlap" << YAML::Value << o.max_overlap;
  out << YAML::Key << "perturbations" << YAML::Value << o.perturbations;
  if (o.first_perturbation != 0) out << YAML::Key << "first_perturbation" << YAML::Value << o.first_perturbation;
  out << YAML::Key << "max_translation" << YAML::Value << o.max_translation;
  out << YAML::Key << "max_angle_deg" << YAML::Value << o.max_angle_deg;
  out << YAML::Key << "grid" << YAML::Value << YAML::Flow << std::vector<int>{o.grid.z1, o.grid.z2, o.grid.linear};
  out << YAML::Key << "filters" << YAML::Value << YAML::Flow << o.filters;
  if (!o.configs.empty()) {  // explicit configurations (robicp tune's stages): [filter, parameter] each
    out << YAML::Key << "configs" << YAML::Value << YAML::BeginSeq;
    for (const auto& c : o.configs) out << YAML::Flow << YAML::BeginSeq << c.filter << c.parameter << YAML::EndSeq;
    out << YAML::EndSeq;
  }
  out << YAML::Key << "config" << YAML::Value << o.config;
  out << YAML::Key << "small_scans" << YAML::Value << o.small_scans;
  out << YAML::Key << "sim_scans" << YAML::Value << o.sim_scans;
  out << YAML::Key << "seed" << YAML::Value << o.seed;
  out << YAML::Key << "shards" << YAML::Value << p.shards;
  out << YAML::Key << "jobs" << YAML::Value << Plan(o).size() << YAML::Comment("informative");
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

PlanFile parse_plan_yaml(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw FileError(where, "line " + std::to_string(e.mark.line + 1), "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) throw FileError(where, "line 1", "expected a robicp plan (a YAML map)");
  if (get<int>(root, "robicp_plan", where) != kFormat)
    throw FileError(where, "line 1", "robicp_plan format " + std::to_string(kFormat) + " expected");
  PlanFile p;
  PlanOptions& o = p.options;
  o.sources = get<std::vector<std::string>>(root, "sources", where);
  o.pairs = get<int>(root, "pairs", where);
  o.min_overlap = get<double>(root, "min_overlap", where);
  o.max_overlap = get<double>(root, "max_overlap", where);
  o.perturbations = get<int>(root, "perturbations", where);
  if (root["first_perturbation"]) o.first_perturbation = root["first_perturbation"].as<int>();
  o.max_translation = get<double>(root, "max_translation", where);
  o.max_angle_deg = get<double>(root, "max_angle_deg", where);
  const auto grid = get<std::vector<int>>(root, "grid", where);
  if (grid.size() != 3) throw FileError(where, "line " + std::to_string(root["grid"].Mark().line + 1), "grid: expected [z1, z2, linear]");
  o.grid = GridSize{grid[0], grid[1], grid[2]};
  o.filters = get<std::vector<std::string>>(root, "filters", where);
  if (root["configs"])
    for (const auto& c : root["configs"]) o.configs.push_back({c[0].as<std::string>(), c[1].as<double>()});
  o.config = get<std::string>(root, "config", where);
  o.small_scans = get<bool>(root, "small_scans", where);
  o.sim_scans = get<int>(root, "sim_scans", where);
  o.seed = get<std::uint64_t>(root, "seed", where);
  p.shards = get<int>(root, "shards", where);
  try {
    const Plan plan(o);
    shard_pairs(plan.pair_count(), p.shards, 0);  // validates the shard count
  } catch (const FileError&) {
    throw;
  } catch (const Error& e) {
    throw FileError(where, "plan", e.what());
  }
  return p;
}

void write_plan_file(const std::string& path, const PlanFile& plan) {
  const std::string text = plan_yaml(plan);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) throw FileError(path, "write", "cannot write the plan file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);  // atomic: never a half-written plan
  if (ec) throw FileError(path, "write", ec.message());
}

PlanFile read_plan_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "open", "cannot read the plan file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_plan_yaml(ss.str(), path);
}

std::vector<int> shard_pairs(int pair_count, int shards, int shard) {
  if (shards < 1 || shards > pair_count)
    throw Error("shards must be in [1, " + std::to_string(pair_count) + "] (whole pairs per shard); got " + std::to_string(shards));
  if (shard < 0 || shard >= shards)
    throw Error("shard " + std::to_string(shard) + " is not in [0, " + std::to_string(shards) + ")");
  const int begin = static_cast<int>(static_cast<long long>(pair_count) * shard / shards);
  const int end = static_cast<int>(static_cast<long long>(pair_count) * (shard + 1) / shards);
  std::vector<int> pairs;
  for (int p = begin; p < end; ++p) pairs.push_back(p);
  return pairs;
}

int shard_of_pair(int pair_count, int shards, int pair) {
  for (int s = 0; s < shards; ++s) {
    const auto p = shard_pairs(pair_count, shards, s);
    if (pair >= p.front() && pair <= p.back()) return s;
  }
  throw Error("pair " + std::to_string(pair) + " is not in the plan");
}

std::string shard_db_path(const std::string& plan_path, int shard) {
  std::filesystem::path p(plan_path);
  p.replace_extension();
  return p.string() + ".shard-" + std::to_string(shard) + ".db";
}

}  // namespace robicp::study
