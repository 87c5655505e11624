#include "robicp/mapping/defaults.hpp"

#include "robicp/pipeline/config.hpp"

namespace robicp::mapping {

const std::string& default_mapping_config_yaml() {
  // What differs from the library's default (Table II + Cauchy MAD): the reading keeps its normals, so it is
  // added to the map as filtered, and matches farther than 0.5 m from the map are dropped.
  static const std::string yaml = R"(# robicp mapping: on top of the default pipeline (robicp list --default-config)
readingDataPointsFilters:
  - RandomSamplingDataPointsFilter: {prob: 0.5}
  - SurfaceNormalDataPointsFilter: {knn: 20, keepNormals: 1, keepDensities: 1}
  - MaxDensityDataPointsFilter: {maxDensity: 10000}
matcher:
  KDTreeMatcher: {knn: 3, maxDist: 0.5}
)";
  return yaml;
}

Pipeline default_mapping_pipeline() {
  Pipeline p = default_pipeline();
  const Pipeline changes = parse_pipeline(default_mapping_config_yaml(), "<default mapping config>");
  p.reading_filters = changes.reading_filters;
  p.matcher = changes.matcher;
  return p;
}

}  // namespace robicp::mapping
