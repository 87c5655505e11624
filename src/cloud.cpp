#include "robicp/cloud.hpp"

#include "robicp/error.hpp"

namespace robicp {

const Eigen::MatrixXf& PointCloud::descriptor(const std::string& name) const {
  auto it = descriptors.find(name);
  if (it == descriptors.end()) throw Error("point cloud has no descriptor '" + name + "'");
  return it->second;
}

void PointCloud::set_descriptor(const std::string& name, Eigen::MatrixXf values) {
  if (values.cols() != size())
    throw Error("descriptor '" + name + "' has " + std::to_string(values.cols()) + " columns, cloud has " +
                std::to_string(size()) + " points");
  descriptors[name] = std::move(values);
}

// Column j of `out` = column keep[j] of `in`, R floats each (R fixed: the copy unrolls).
template <int R>
static void gather_columns(const float* in, const std::vector<Index>& keep, float* out) {
  for (size_t j = 0; j < keep.size(); ++j)
    for (int r = 0; r < R; ++r) out[j * R + r] = in[keep[j] * R + r];
}

template <typename M>
static M select_columns(const M& m, const std::vector<Index>& keep) {
  M out(m.rows(), static_cast<Index>(keep.size()));
  // The common row counts (densities, normals, eigVectors) without a per-column loop of unknown length.
  switch (m.rows()) {
    case 1: gather_columns<1>(m.data(), keep, out.data()); break;
    case 3: gather_columns<3>(m.data(), keep, out.data()); break;
    case 9: gather_columns<9>(m.data(), keep, out.data()); break;
    default:
      for (size_t j = 0; j < keep.size(); ++j) out.col(static_cast<Index>(j)) = m.col(keep[j]);
  }
  return out;
}

void PointCloud::select(const std::vector<Index>& keep) {
  const bool normals_present = has_normals();
  points = select_columns(points, keep);
  if (normals_present) normals = select_columns(normals, keep);
  for (auto& [name, d] : descriptors) d = select_columns(d, keep);
}

void PointCloud::transform(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  points = (R * points).colwise() + t;
  if (has_normals()) normals = R * normals;
  auto it = descriptors.find("observationDirections");
  if (it != descriptors.end() && it->second.rows() == 3) it->second = R * it->second;
}

void PointCloud::check_consistent() const {
  if (normals.cols() != 0 && normals.cols() != size())
    throw Error("normals have " + std::to_string(normals.cols()) + " columns, cloud has " +
                std::to_string(size()) + " points");
  for (const auto& [name, d] : descriptors)
    if (d.cols() != size())
      throw Error("descriptor '" + name + "' has " + std::to_string(d.cols()) + " columns, cloud has " +
                  std::to_string(size()) + " points");
}

Index PointCloud::count_non_finite() const {
  Index n = 0;
  for (Index i = 0; i < size(); ++i) n += points.col(i).allFinite() ? 0 : 1;
  return n;
}

Eigen::Vector3d finite_centroid(const Eigen::Ref<const Matrix3Xf>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Index n = 0;
  for (Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) continue;
    sum += points.col(i).cast<double>();
    ++n;
  }
  return n > 0 ? Eigen::Vector3d(sum / static_cast<double>(n)) : Eigen::Vector3d::Zero();
}

Matrix3Xf centred_on(const Eigen::Ref<const Matrix3Xf>& points, const Eigen::Vector3d& origin) {
  return (points.cast<double>().colwise() - origin).cast<float>();
}

}  // namespace robicp
