#include "robicp/view/scene.hpp"

namespace robicp::view {

Eigen::Matrix4f map_matrix(const Eigen::Isometry3d& transform, double scale) {
  Eigen::Matrix4d m = transform.matrix();
  m.topLeftCorner<3, 3>() *= scale;
  return m.cast<float>();
}

namespace {
Eigen::Matrix3Xf moved(const Eigen::Matrix3Xf& points, const Eigen::Matrix4f& m) {
  return (m.topLeftCorner<3, 3>() * points).colwise() + m.topRightCorner<3, 1>();
}
}  // namespace

Scene scene_of(const Eigen::Matrix3Xf& reference, const TracedRun& run) {
  Scene s;
  s.reference = reference;
  const auto& its = run.trace.iterations();
  const Eigen::Matrix3Xf& reading = run.trace.reading().points;
  s.before = moved(reading, map_matrix(run.initial, 1));
  s.after = its.empty() ? s.before : moved(reading, map_matrix(its.back().transform, its.back().scale));
  s.weights = its.empty() ? Eigen::ArrayXf::Constant(reading.cols(), -1) : run.trace.point_weights(its.size() - 1);
  return s;
}

Eigen::Matrix3Xf decimate(const Eigen::Matrix3Xf& points, Eigen::Index budget) {
  const Eigen::Index n = points.cols();
  const Eigen::Index stride = budget > 0 && n > budget ? (n + budget - 1) / budget : 1;
  Eigen::Matrix3Xf out(3, (n + stride - 1) / stride);
  for (Eigen::Index i = 0, j = 0; i < n; i += stride, ++j) out.col(j) = points.col(i);
  return out;
}

}  // namespace robicp::view
