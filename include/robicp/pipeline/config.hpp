#pragma once
// YAML configuration with libpointmatcher's module and parameter names -> Pipeline; the module registry.
#include <string>

#include "robicp/pipeline/icp.hpp"

namespace robicp {

struct Registries {
  Registry<DataFilter> data_filters{"data filter"};
  Registry<OutlierFilter> outlier_filters{"outlier filter"};
  Registry<ErrorMinimizer> error_minimizers{"error minimizer"};
  Registry<TransformationChecker> checkers{"transformation checker"};
  std::vector<ModuleSpec> matchers;  // KDTreeMatcher, KDTreeVarDistMatcher, NullMatcher
  Registry<Inspection> inspectors{"inspector"};
  Registry<Logging> loggers{"logger"};
};
// Every module robicp knows, with parameters and documentation.
const Registries& registries();

// The paper's Table II pipeline with Cauchy MAD (k = 0.8), as YAML. The built-in default.
const std::string& default_config_yaml();
Pipeline default_pipeline();

// Parses a libpointmatcher-style YAML config. Errors (ConfigError) name the source, the line, the module
// and parameter, and list what is valid.
Pipeline parse_pipeline(const std::string& yaml_text, const std::string& source = "<config>");
Pipeline load_pipeline(const std::string& path);

}  // namespace robicp
