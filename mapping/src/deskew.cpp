#include "robicp/mapping/deskew.hpp"

#include <cmath>

#include "robicp/error.hpp"

namespace robicp::mapping {

namespace {
using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

// The left Jacobian of SO(3), V in t = V rho (Barfoot 2017, Eq. 7.77); series near 0.
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = hat(w);
  if (th < 1e-6) return Eigen::Matrix3d::Identity() + W / 2 + W * W / 6;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(th)) / (th * th) * W + (th - std::sin(th)) / (th * th * th) * W * W;
}
}  // namespace

Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.head<3>(), rho = xi.tail<3>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? Eigen::Vector3d(w.normalized()) : Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = left_jacobian(w) * rho;
  return T;
}

Vector6d se3_log(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd aa(T.linear());
  const Eigen::Vector3d w = aa.angle() * aa.axis();
  Vector6d xi;
  xi.head<3>() = w;
  xi.tail<3>() = left_jacobian(w).inverse() * T.translation();
  return xi;
}

const char* const* time_descriptors() {
  static const char* const names[] = {"time", "timestamp", "t", nullptr};
  return names;
}

std::string time_descriptor(const PointCloud& scan) {
  for (const char* const* n = time_descriptors(); *n; ++n)
    if (scan.has(*n)) return *n;
  return "";
}

void deskew(PointCloud& scan, const std::string& time_field, const Eigen::Isometry3d& motion) {
  const Eigen::MatrixXf& t = scan.descriptor(time_field);
  if (t.rows() != 1) throw Error("deskew: descriptor '" + time_field + "' has " + std::to_string(t.rows()) + " rows, expected 1");
  if (scan.size() == 0) return;
  const float first = t.minCoeff(), last = t.maxCoeff();
  if (!(last > first)) return;
  const Vector6d xi = se3_log(motion);
  for (Index i = 0; i < scan.size(); ++i) {
    const double s = (static_cast<double>(t(0, i)) - first) / (static_cast<double>(last) - first);
    const Eigen::Isometry3d at = se3_exp((s - 0.5) * xi);  // the scanner at s, seen from the middle of the sweep
    scan.points.col(i) = (at * scan.points.col(i).cast<double>()).cast<float>();
    if (scan.has_normals()) scan.normals.col(i) = (at.linear() * scan.normals.col(i).cast<double>()).cast<float>();
  }
}

}  // namespace robicp::mapping
