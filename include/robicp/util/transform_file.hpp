#pragma once
// 4x4 homogeneous transforms as text: 16 numbers, row-major, one row per line.
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace robicp {

// M as a rigid transform with its rotation re-orthonormalized (SVD), or nullopt if M is not one within 1e-4.
std::optional<Eigen::Isometry3d> rigid_transform(const Eigen::Matrix4d& M);
// Throws FileError naming the file and line if it does not hold a 4x4 rigid transform (as rigid_transform).
Eigen::Isometry3d read_transform(const std::string& path);
// Written with 17 significant digits: the numbers read back exactly.
void write_transform(const std::string& path, const Eigen::Isometry3d& T);
std::string format_transform(const Eigen::Isometry3d& T, int digits = 9);
// Any 4x4, e.g. a similarity [s R | t] (Result::matrix); same format.
void write_transform(const std::string& path, const Eigen::Matrix4d& M);
std::string format_transform(const Eigen::Matrix4d& M, int digits = 9);

}  // namespace robicp
