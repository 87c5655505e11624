// Censi's (2007) ICP covariance for the point-to-plane and point-to-point steps, accumulated in one pass.
#include "censi_covariance.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

namespace robicp {

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;  // no heap

constexpr double kSingular = 1e-12;  // Hessian eigenvalues below this fraction of the largest: not invertible

// H = sum w g g^T (half the Hessian of J), M = sum w^2 c c^T over the ranges z (a quarter of d2J/dzdx squared):
// the factors 2 cancel in H^-1 M H^-1.
struct Sums {
  Matrix6d H = Matrix6d::Zero(), M = Matrix6d::Zero();
};

Eigen::Vector3d direction(const Eigen::Vector3d& v) {
  const double r = v.norm();
  return r > 0 ? Eigen::Vector3d(v / r) : Eigen::Vector3d::Zero();
}

struct Pair {
  Eigen::Vector3d p, q, moved;  // reading, reference, reading moved by the step
  double w;
};

Pair load(const MatchedPairs& pairs, size_t m, const Eigen::Isometry3d& step) {
  Pair x;
  x.p = pairs.reading.col(pairs.reading_ids[m]).cast<double>();
  x.q = pairs.reference.col(pairs.reference_ids[m]).cast<double>();
  x.moved = step * x.p;
  x.w = pairs.weights[static_cast<Index>(m)];
  return x;
}

// sigma^2 H^-1 M H^-1 over the free DoFs, zero elsewhere.
std::optional<Matrix6d> sandwich(const Sums& s, FreeDofs free, double sigma) {
  static constexpr int all[6] = {0, 1, 2, 3, 4, 5};
  const int k = free == FreeDofs::All ? 6 : free == FreeDofs::XYZYaw ? 4 : 3;
  const int* idx = all + (k == 6 ? 0 : 2);  // XYYaw: rz, tx, ty; XYZYaw: rz, tx, ty, tz
  Small H(k, k), M(k, k);
  for (int r = 0; r < k; ++r) {
    for (int c = 0; c < k; ++c) {
      H(r, c) = s.H(idx[r], idx[c]);
      M(r, c) = s.M(idx[r], idx[c]);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Small> es(H);
  const double lmax = es.eigenvalues()(k - 1);
  if (!(lmax > 0) || !(es.eigenvalues()(0) > kSingular * lmax)) return std::nullopt;
  const Small Hinv = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  const Small C = sigma * sigma * Hinv * M * Hinv;
  Matrix6d out = Matrix6d::Zero();
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) out(idx[r], idx[c]) = 0.5 * (C(r, c) + C(c, r));  // exactly symmetric
  return out;
}

}  // namespace

ModuleSpec with_covariance(ModuleSpec base, const std::string& name) {
  base.doc = base.name + ", and the covariance of the estimate from range noise (Censi 2007)";
  base.name = name;
  base.params.push_back(double_param("sensorStdDev", 0.01,
                                     "Standard deviation (m) of the range of every matched point, along its line of "
                                     "sight from the reference's centroid (the origin the minimizer sees)",
                                     0, std::numeric_limits<double>::infinity(), false, true));
  return base;
}

std::optional<Matrix6d> point_to_plane_covariance(const MatchedPairs& pairs, const Eigen::Isometry3d& step, bool planar,
                                                  FreeDofs free, double sigma) {
  Sums s;
  const Eigen::Matrix3d& R = step.linear();
  for (size_t m = 0; m < pairs.reading_ids.size(); ++m) {
    const Pair x = load(pairs, m, step);
    if (!(x.w > 0)) continue;
    Eigen::Vector3d n = pairs.reference_normals->col(pairs.reference_ids[m]).cast<double>();
    if (planar) n.z() = 0;
    const Eigen::Vector3d Rd = R * direction(x.p);
    const double e = n.dot(x.moved - x.q);
    Vector6 g, c;
    g << x.moved.cross(n), n;                                       // de/dx
    c << n.dot(Rd) * g.head<3>() + e * Rd.cross(n), n.dot(Rd) * n;  // d(e de/dx)/dr, reading range
    const double c_ref = n.dot(direction(x.q));                     // the reference range's term is -c_ref g
    const Matrix6d gg = g * g.transpose();
    s.H.noalias() += x.w * gg;
    s.M.noalias() += (x.w * x.w) * (c * c.transpose() + (c_ref * c_ref) * gg);
  }
  return sandwich(s, free, sigma);
}

std::optional<Matrix6d> point_to_point_covariance(const MatchedPairs& pairs, const Eigen::Isometry3d& step,
                                                  double sigma) {
  Sums s;
  const Eigen::Matrix3d& R = step.linear();
  for (size_t m = 0; m < pairs.reading_ids.size(); ++m) {
    const Pair x = load(pairs, m, step);
    if (!(x.w > 0)) continue;
    // Summed over the three coordinate residuals e_k = u_k . (moved - q): sum_k g_k g_k^T = G G^T with
    // G = [[moved]x ; I], and the range terms reduce to (q x Rd, Rd) and -(moved x d_q, d_q).
    const Eigen::Vector3d Rd = R * direction(x.p), dq = direction(x.q);
    Eigen::Matrix<double, 6, 3> G;
    G.topRows<3>() << 0, -x.moved.z(), x.moved.y(), x.moved.z(), 0, -x.moved.x(), -x.moved.y(), x.moved.x(), 0;
    G.bottomRows<3>().setIdentity();
    Vector6 c, c_ref;
    c << x.q.cross(Rd), Rd;
    c_ref << -x.moved.cross(dq), -dq;
    s.H.noalias() += x.w * G * G.transpose();
    s.M.noalias() += (x.w * x.w) * (c * c.transpose() + c_ref * c_ref.transpose());
  }
  return sandwich(s, FreeDofs::All, sigma);
}

}  // namespace robicp
