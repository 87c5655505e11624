#include "robicp/pipeline/config.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace robicp {

namespace {
Registries make_registries() {
  Registries r;
  register_data_filters(r.data_filters);
  register_outlier_filters(r.outlier_filters);
  register_error_minimizers(r.error_minimizers);
  register_transformation_checkers(r.checkers);
  r.matchers = matcher_specs();
  register_inspectors(r.inspectors);
  register_loggers(r.loggers);
  return r;
}

struct Ctx {
  std::string source;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    const auto m = n.Mark();
    throw ConfigError(source + (m.line >= 0 ? ":" + std::to_string(m.line + 1) : "") + ": " + what);
  }
};

// A key or module name as text: a null, list or map there is a ConfigError, not yaml-cpp's bad conversion.
std::string name_of(const YAML::Node& n, const Ctx& ctx, const std::string& what) {
  if (!n.IsScalar())
    ctx.fail(n, "expected " + what + " (a plain name), found " + (n.IsSequence() || n.IsMap() ? "a list or map" : "nothing"));
  return n.Scalar();
}

// A parameter's value: a scalar, or a list of scalars as libpointmatcher passes it on, "[a, b, c]".
std::string param_value(const YAML::Node& v, const Ctx& ctx, const std::string& key) {
  if (v.IsScalar()) return v.Scalar();
  if (!v.IsSequence()) ctx.fail(v, "parameter '" + key + "' must be a scalar or a list of scalars");
  std::string list = "[";
  for (const auto& item : v) {
    if (!item.IsScalar()) ctx.fail(item, "parameter '" + key + "' must be a scalar or a list of scalars");
    list += (list.size() > 1 ? ", " : "") + item.Scalar();
  }
  return list + "]";
}

// A module entry is "Name" or {Name: {param: value, ...}}.
std::pair<std::string, std::map<std::string, std::string>> module_entry(const YAML::Node& n, const Ctx& ctx) {
  if (n.IsScalar()) return {n.Scalar(), {}};
  if (!n.IsMap() || n.size() != 1) ctx.fail(n, "expected a module name or a map {ModuleName: {parameters}}");
  // yaml-cpp's iterator yields a temporary pair: copy the nodes (they are handles) before it goes.
  const auto entry = *n.begin();
  const std::string name = name_of(entry.first, ctx, "a module name");
  const YAML::Node p = entry.second;
  std::map<std::string, std::string> params;
  if (p.IsMap()) {
    for (const auto& kv : p) {
      const std::string key = name_of(kv.first, ctx, "a parameter name of '" + name + "'");
      params[key] = param_value(kv.second, ctx, key);
    }
  } else if (!p.IsNull()) {
    ctx.fail(p, "parameters of '" + name + "' must be a map");
  }
  return {name, params};
}

template <class Base>
std::shared_ptr<const Base> create(const Registry<Base>& reg, const YAML::Node& n, const Ctx& ctx) {
  auto [name, params] = module_entry(n, ctx);
  try {
    return reg.create(name, params);
  } catch (const ConfigError& e) {
    ctx.fail(n, e.what());
  }
}

template <class Base>
std::vector<std::shared_ptr<const Base>> create_list(const Registry<Base>& reg, const YAML::Node& n, const Ctx& ctx) {
  std::vector<std::shared_ptr<const Base>> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) ctx.fail(n, "expected a list of modules");
  for (const auto& e : n) out.push_back(create(reg, e, ctx));
  return out;
}

MatcherOptions make_matcher(const YAML::Node& n, const Ctx& ctx) {
  auto [name, raw] = module_entry(n, ctx);
  std::string valid;
  for (const ModuleSpec& spec : registries().matchers) {
    valid += (valid.empty() ? "" : ", ") + spec.name;
    if (name != spec.name) continue;
    try {
      return matcher_options(name, spec.validate(raw));
    } catch (const ConfigError& e) {
      ctx.fail(n, e.what());
    }
  }
  ctx.fail(n, "unknown matcher '" + name + "'; valid: " + valid);
}

// One module of `key` (inspector, logger), the default one if the key is absent.
template <class Options>
Options create_one(const Registry<Options>& reg, const YAML::Node& n, const Ctx& ctx) {
  return n ? *create(reg, n, ctx) : Options{};
}

// libpointmatcher filters the reading again at each iteration with these; robicp filters it once.
void refuse_step_filters(const YAML::Node& n, const Ctx& ctx) {
  if (!n || n.IsNull() || (n.IsSequence() && n.size() == 0)) return;
  ctx.fail(n, "readingStepDataPointsFilters (filters applied to the reading at every iteration) are not supported: "
              "robicp filters the reading once; move them to readingDataPointsFilters");
}

const char* const kTopLevel[] = {"readingDataPointsFilters", "readingStepDataPointsFilters", "referenceDataPointsFilters",
                                 "matcher", "outlierFilters", "errorMinimizer", "transformationCheckers", "inspector",
                                 "logger"};
}  // namespace

const Registries& registries() {
  static const Registries r = make_registries();
  return r;
}

const std::string& default_config_yaml() {
  // Paper Table II; outlier filter Cauchy MAD at k = 0.8 (paper Table III, "All").
  static const std::string yaml = R"(# robicp default: the pipeline of Babin et al. 2019, Table II, with Cauchy MAD.
readingDataPointsFilters:
  - SurfaceNormalDataPointsFilter: {knn: 20, keepNormals: 0, keepDensities: 1}
  - MaxDensityDataPointsFilter: {maxDensity: 10000}
  - RandomSamplingDataPointsFilter: {prob: 0.75}
referenceDataPointsFilters:
  - SurfaceNormalDataPointsFilter: {knn: 20, keepNormals: 1, keepDensities: 1}
  - MaxDensityDataPointsFilter: {maxDensity: 10000}
matcher:
  KDTreeMatcher: {knn: 3}
outlierFilters:
  - RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}
errorMinimizer: PointToPlaneErrorMinimizer
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 0.001, minDiffTransErr: 0.001, smoothLength: 3}
  - CounterTransformationChecker: {maxIterationCount: 40}
)";
  return yaml;
}

Pipeline default_pipeline() { return parse_pipeline(default_config_yaml(), "<default config>"); }

Pipeline parse_pipeline(const std::string& text, const std::string& source) {
  const Ctx ctx{source};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) ctx.fail(root, "expected a map with keys such as readingDataPointsFilters, matcher, outlierFilters");
  for (const auto& kv : root) {
    const std::string key = name_of(kv.first, ctx, "a top-level key");
    bool known = false;
    for (const char* k : kTopLevel) known |= key == k;
    if (!known) {
      std::string valid;
      for (const char* k : kTopLevel) valid += (valid.empty() ? "" : ", ") + std::string(k);
      ctx.fail(kv.first, "unknown key '" + key + "'; valid: " + valid);
    }
  }
  const Registries& reg = registries();
  Pipeline p;
  p.logging = create_one(reg.loggers, root["logger"], ctx);
  p.inspection = create_one(reg.inspectors, root["inspector"], ctx);
  refuse_step_filters(root["readingStepDataPointsFilters"], ctx);
  p.reading_filters = create_list(reg.data_filters, root["readingDataPointsFilters"], ctx);
  p.reference_filters = create_list(reg.data_filters, root["referenceDataPointsFilters"], ctx);
  if (root["matcher"]) p.matcher = make_matcher(root["matcher"], ctx);
  p.outlier_filters = create_list(reg.outlier_filters, root["outlierFilters"], ctx);
  if (!root["errorMinimizer"]) ctx.fail(root, "missing 'errorMinimizer'");
  p.minimizer = create(reg.error_minimizers, root["errorMinimizer"], ctx);
  p.checkers = create_list(reg.checkers, root["transformationCheckers"], ctx);
  if (p.checkers.empty()) ctx.fail(root, "'transformationCheckers' is empty: add CounterTransformationChecker");
  return p;
}

Pipeline load_pipeline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_pipeline(ss.str(), path);
}

}  // namespace robicp
