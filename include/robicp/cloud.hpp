#pragma once
// PointCloud: float positions, optional normals, named per-point descriptors.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

namespace robicp {

using Matrix3Xf = Eigen::Matrix<float, 3, Eigen::Dynamic>;
using Index = Eigen::Index;

struct PointCloud {
  Matrix3Xf points;   // 3 x N
  Matrix3Xf normals;  // 3 x N, or 3 x 0 when absent
  // Named descriptors, each dim x N: "densities" (1), "intensity" (1), "observationDirections" (3), ...
  std::map<std::string, Eigen::MatrixXf> descriptors;

  Index size() const { return points.cols(); }
  bool empty() const { return points.cols() == 0; }
  bool has_normals() const { return normals.cols() == points.cols() && points.cols() > 0; }
  bool has(const std::string& descriptor) const { return descriptors.count(descriptor) > 0; }
  // Throws robicp::Error naming the descriptor if it is missing.
  const Eigen::MatrixXf& descriptor(const std::string& name) const;
  // Sets a descriptor; throws if its column count differs from size().
  void set_descriptor(const std::string& name, Eigen::MatrixXf values);

  // Keeps the listed columns (in that order) of points, normals and every descriptor.
  void select(const std::vector<Index>& keep);
  // Rigid transform of points and normals (and observation directions).
  void transform(const Eigen::Isometry3d& T);
  // Throws robicp::Error if normals or a descriptor have a column count other than size().
  void check_consistent() const;
  // Number of points with a NaN or infinite coordinate.
  Index count_non_finite() const;
};

// Centroid of the finite points (zero if none): one NaN must not turn every centred point into NaN.
Eigen::Vector3d finite_centroid(const Eigen::Ref<const Matrix3Xf>& points);
// The points relative to `origin`, subtracted in double: a float origin far from zero would be off by up to its
// ulp (6 cm at 1e6 m).
Matrix3Xf centred_on(const Eigen::Ref<const Matrix3Xf>& points, const Eigen::Vector3d& origin);

}  // namespace robicp
