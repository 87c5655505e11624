#pragma once
// What a module needs from the cloud before it runs: normals or a named descriptor of a given size. A missing
// one is an error that names it, the module that needs it and the data filter that makes it, so that a chain in
// the wrong order says how to fix it (libpointmatcher's descriptors travel through the chain the same way).
#include <Eigen/Core>
#include <string>

#include "robicp/cloud.hpp"

namespace robicp {

// The data filters that write descriptor `name` (with the parameter that turns it on), in words; empty if none.
std::string descriptor_producers(const std::string& name);

// cloud.normals, or robicp::Error "<user> needs normals; add SurfaceNormalDataPointsFilter ... before it".
const Matrix3Xf& require_normals(const PointCloud& cloud, const std::string& user);

// The descriptor, checked to have `rows` rows (any if rows < 0), or robicp::Error naming it, `user` and its
// producers.
const Eigen::MatrixXf& require_descriptor(const PointCloud& cloud, const std::string& name, const std::string& user,
                                          Index rows = -1);

}  // namespace robicp
