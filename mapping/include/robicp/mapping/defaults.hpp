#pragma once
// The default mapping pipeline: the library default (Table II, Cauchy MAD k = 0.8) with the reading thinned before
// its normals so that one filtered cloud serves both the registration and the map (real time at 10 Hz).
#include <string>

#include "robicp/pipeline/icp.hpp"

namespace robicp::mapping {

const std::string& default_mapping_config_yaml();
Pipeline default_mapping_pipeline();

}  // namespace robicp::mapping
