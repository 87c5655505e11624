#include "robicp/mapping/defaults.hpp"

#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"

namespace robicp::mapping {

namespace {
// Replaces the one occurrence of `from` in `text`; a missing one means the library default changed shape.
void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw Error("default mapping config: the default config has no '" + from + "'");
  text.replace(at, from.size(), to);
}
}  // namespace

const std::string& default_mapping_config_yaml() {
  // The library default (Table II + Cauchy MAD) but: the reading keeps its normals, so it goes into the map as
  // filtered, and matches farther than 0.5 m from the map are dropped (the prior is within centimetres).
  static const std::string yaml = [] {
    std::string text = default_config_yaml();
    const auto begin = text.find("readingDataPointsFilters:"), end = text.find("referenceDataPointsFilters:");
    if (begin == std::string::npos || end == std::string::npos) throw Error("default mapping config: no filter lists");
    text.replace(begin, end - begin,
                 "readingDataPointsFilters:\n"
                 "  - RandomSamplingDataPointsFilter: {prob: 0.3}\n"
                 "  - SurfaceNormalDataPointsFilter: {knn: 20, keepNormals: 1, keepDensities: 1}\n"
                 "  - MaxDensityDataPointsFilter: {maxDensity: 10000}\n");
    replace(text, "KDTreeMatcher: {knn: 3}", "KDTreeMatcher: {knn: 3, maxDist: 0.5}");
    replace(text, "# robicp default:", "# robicp mapping default (robicp map), from the library default:");
    return text;
  }();
  return yaml;
}

Pipeline default_mapping_pipeline() { return parse_pipeline(default_mapping_config_yaml(), "<default mapping config>"); }

}  // namespace robicp::mapping
