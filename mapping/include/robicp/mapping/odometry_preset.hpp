#pragma once
// `robicp map --preset odometry`: a pipeline for streaming lidar scans. Each scan is voxel-downsampled (one
// point per voxel, its normal from the voxels around it, at most 8000 points), matched to its nearest map point within a gate
// adapted to the motion model's error (AdaptiveGate), weighted by a robust function of the paper with a MAD
// scale, and deskewed when its points carry times. The paper's pipeline stays `map`'s default.
#include <string>

#include "robicp/mapping/mapper.hpp"
#include "robicp/pipeline/icp.hpp"

namespace robicp::mapping {

const std::string& odometry_config_yaml();
Pipeline odometry_pipeline();
// The preset's map density (points per m^3: 2 per 0.2 m cell), a quarter of the paper pipeline's: the reading
// already has one point per voxel.
constexpr double kOdometryMapDensity = 250;
// `base` with the preset's gate (its max_range from `max_range`, the scans' reach), deskewing and, unless
// `keep_density`, its map density.
MapperOptions odometry_mapper_options(MapperOptions base, double max_range, bool keep_density = false);

}  // namespace robicp::mapping
