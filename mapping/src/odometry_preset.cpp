#include "robicp/mapping/odometry_preset.hpp"

#include <algorithm>

#include "robicp/pipeline/config.hpp"

namespace robicp::mapping {

const std::string& odometry_config_yaml() {
  // The matcher's maxDist is the adaptive gate's initial value; the mapper sets it before every scan.
  static const std::string yaml = R"(# robicp odometry preset (robicp map --preset odometry): streaming scans.
readingDataPointsFilters:
  - VoxelGridDataPointsFilter: {vSizeX: 0.3, vSizeY: 0.3, vSizeZ: 0.3}
  - SurfaceNormalDataPointsFilter: {knn: 10, keepNormals: 1}
  - MaxPointCountDataPointsFilter: {maxCount: 8000}
referenceDataPointsFilters:
  - SurfaceNormalDataPointsFilter: {knn: 10, keepNormals: 1}
matcher:
  KDTreeMatcher: {knn: 1, maxDist: 2}
outlierFilters:
  - RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}
errorMinimizer: PointToPlaneErrorMinimizer
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 0.0001, minDiffTransErr: 0.0001, smoothLength: 2}
  - CounterTransformationChecker: {maxIterationCount: 30}
)";
  return yaml;
}

Pipeline odometry_pipeline() { return parse_pipeline(odometry_config_yaml(), "<odometry preset>"); }

MapperOptions odometry_mapper_options(MapperOptions base, double max_range, bool keep_density) {
  if (!keep_density) base.window.max_density = kOdometryMapDensity;
  GateOptions gate;
  gate.max_range = std::max(1.0, max_range);
  base.gate = gate;
  base.deskew = true;
  return base;
}

}  // namespace robicp::mapping
