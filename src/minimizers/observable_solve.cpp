// Eigen-analysis of the 6x6 normal equations and the solve restricted to their observable subspace
// (solution remapping, Zhang, Kaess & Singh 2016).
#include "observable_solve.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

namespace robicp {

namespace {

using Basis6 = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;

constexpr double kNumericalFloor = 1e-12;  // eigen-directions below this ratio are never inverted

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// x = M y with y = (L omega, t'): rotation about `centre` (t = t' + centre x omega), scaled by L.
Matrix6d centred_scaled_basis(const Eigen::Vector3d& centre, double length) {
  Matrix6d M = Matrix6d::Identity();
  M.block<3, 3>(3, 0) = skew(centre);
  M.leftCols<3>() /= length;
  return M;
}

// Unit vector, sign fixed so that its largest component is positive.
Eigen::Vector3d canonical(Eigen::Vector3d v) {
  v.normalize();
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  return v(i) < 0 ? Eigen::Vector3d(-v) : v;
}

// Splits an orthonormal basis U of unobservable directions (in y coordinates) into translation directions
// and rotation axes: rotating the basis by the SVD of its translation block separates the two. A rotation
// direction (L omega, t') turns about the axis through centre + omega x t' / |omega|^2.
void classify(const Basis6& U, const Eigen::Vector3d& centre, double L, ObservableSolution& out,
              std::vector<Eigen::Vector3d>& axis_points) {
  const Eigen::Index u = U.cols();
  using Block3 = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 6>;
  const Block3 Ut = U.bottomRows<3>();
  const Eigen::JacobiSVD<Block3> svd(Ut, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Basis6 W = U * svd.matrixV();
  for (Eigen::Index i = 0; i < u; ++i) {
    const double s = i < svd.singularValues().size() ? svd.singularValues()(i) : 0.0;
    if (s * s >= 0.5) {
      out.lost_translations.push_back(canonical(svd.matrixU().col(i)));
      continue;
    }
    const Eigen::Vector3d omega = W.col(i).head<3>() / L, t = W.col(i).tail<3>();
    out.lost_rotations.push_back(canonical(omega));
    axis_points.push_back(centre + omega.cross(t) / omega.squaredNorm());
  }
}

// The point closest (least squares) to every lost rotation axis, e.g. a sphere's centre; of several such
// points (one axis, parallel axes), the one nearest `centre`.
Eigen::Vector3d common_point(const std::vector<Eigen::Vector3d>& axes, const std::vector<Eigen::Vector3d>& points,
                             const Eigen::Vector3d& centre) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < axes.size(); ++i) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axes[i] * axes[i].transpose();  // normal to axis i
    S += P;
    r += P * (points[i] - centre);
  }
  return centre + S.completeOrthogonalDecomposition().solve(r);  // minimum-norm offset
}

std::string vec_text(const Eigen::Vector3d& v) {
  auto c = [](double x) { return std::fabs(x) < 0.005 ? 0.0 : x; };  // no "-0.00"
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", c(v.x()), c(v.y()), c(v.z()));
  return buf;
}

std::string message(const ObservableSolution& s, double threshold) {
  std::string m;
  if (!s.lost_translations.empty()) m = describe_lost(s.lost_translations, "translation", "along");
  if (!s.lost_rotations.empty())
    m += (m.empty() ? "" : " and ") + describe_lost(s.lost_rotations, "rotation", "about") + " through " +
         vec_text(s.rotation_centre);
  char buf[128];
  std::snprintf(buf, sizeof buf, " unobservable (eigenvalue ratio %.1e < %.1e); not updated", s.min_ratio, threshold);
  return m + buf;
}

// Pseudo-inverse solve of the K free DoFs `idx` of (Ay, by): eigen-directions with lambda < cut * lambda_max
// get no update (solution remapping) and are appended to `lost` (6-vectors in y coordinates).
template <int K>
void solve_block(const Matrix6d& Ay, const Vector6d& by, const int (&idx)[K], double cut, Vector6d& y, Basis6& lost,
                 double& min_ratio) {
  Eigen::Matrix<double, K, K> Ak;
  Eigen::Matrix<double, K, 1> bk;
  for (int r = 0; r < K; ++r) {
    bk(r) = by(idx[r]);
    for (int c = 0; c < K; ++c) Ak(r, c) = Ay(idx[r], idx[c]);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, K, K>> es(Ak);  // eigenvalues ascending
  const auto& ev = es.eigenvalues();
  const double lmax = ev(K - 1);
  min_ratio = lmax > 0 ? std::max(ev(0), 0.0) / lmax : 0.0;
  for (int i = 0; i < K; ++i) {
    const auto v = es.eigenvectors().col(i);
    if (lmax > 0 && ev(i) >= cut * lmax) {
      const double coef = v.dot(bk) / ev(i);
      for (int r = 0; r < K; ++r) y(idx[r]) += coef * v(r);
      continue;
    }
    lost.conservativeResize(6, lost.cols() + 1);
    lost.col(lost.cols() - 1).setZero();
    for (int r = 0; r < K; ++r) lost(idx[r], lost.cols() - 1) = v(r);
  }
}

}  // namespace

std::string describe_lost(const std::vector<Eigen::Vector3d>& dirs, const char* what, const char* prep) {
  const std::string w = what;
  if (dirs.size() == 1) return w + " " + prep + " " + vec_text(dirs[0]);
  if (dirs.size() == 2)
    return w + " " + prep + " any direction normal to " + vec_text(canonical(dirs[0].cross(dirs[1])));
  return w + " (every direction)";
}

ObservableSolution solve_observable(const Matrix6d& A, const Vector6d& b, const Eigen::Vector3d& centre,
                                    double length, FreeDofs free, double threshold) {
  const double L = std::isfinite(length) && length > 1e-9 ? length : 1.0;
  const Matrix6d M = centred_scaled_basis(centre, L);
  const Matrix6d Ay = M.transpose() * A * M;  // same energy, in y = (L omega, t') coordinates
  const Vector6d by = M.transpose() * b;
  static constexpr int all[6] = {0, 1, 2, 3, 4, 5}, xy_yaw[3] = {2, 3, 4}, xyz_yaw[4] = {2, 3, 4, 5};
  ObservableSolution out;
  Vector6d y = Vector6d::Zero();
  Basis6 lost(6, 0);
  const double cut = std::max(threshold, kNumericalFloor);
  switch (free) {
    case FreeDofs::All: solve_block(Ay, by, all, cut, y, lost, out.min_ratio); break;
    case FreeDofs::XYYaw: solve_block(Ay, by, xy_yaw, cut, y, lost, out.min_ratio); break;
    case FreeDofs::XYZYaw: solve_block(Ay, by, xyz_yaw, cut, y, lost, out.min_ratio); break;
  }
  out.x = y;
  out.x.head<3>() /= L;  // (omega, t') about the centre
  if (lost.cols() > 0) {
    out.degenerate = true;
    std::vector<Eigen::Vector3d> axis_points;
    classify(lost, centre, L, out, axis_points);
    if (!axis_points.empty()) out.rotation_centre = common_point(out.lost_rotations, axis_points, centre);
    out.degeneracy = message(out, threshold);
  }
  return out;
}

}  // namespace robicp
