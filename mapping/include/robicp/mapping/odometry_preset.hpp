#pragma once
// `robicp map --preset odometry`: a pipeline for streaming lidar scans. Each scan is voxel-downsampled (one
// point per voxel, its normal from the voxels around it), matched to its nearest map point within a gate
// adapted to the motion model's error (AdaptiveGate), weighted by a robust function of the paper with a MAD
// scale, and deskewed when its points carry times. The paper's pipeline stays `map`'s default.
#include <string>

#include "robicp/mapping/mapper.hpp"
#include "robicp/pipeline/icp.hpp"

namespace robicp::mapping {

const std::string& odometry_config_yaml();
Pipeline odometry_pipeline();
// `base` with the preset's gate (its max_range from `max_range`, the scans' reach), deskewing and map window.
MapperOptions odometry_mapper_options(MapperOptions base, double max_range);

}  // namespace robicp::mapping
