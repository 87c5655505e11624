// Weighted closed form of min sum w |s R p + t - q|^2 (Umeyama 1991; paper Eq. 3 with s = 1).
#include "procrustes.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "observable_solve.hpp"
#include "pair_checks.hpp"
#include "robicp/error.hpp"

namespace robicp {

namespace {

struct Moments {
  double w = 0;
  long positive = 0;
  Eigen::Vector3d mp = Eigen::Vector3d::Zero(), mq = Eigen::Vector3d::Zero();  // weighted centroids
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum w (q - mq)(p - mp)^T
  double spread_p = 0, spread_q = 0;            // weighted RMS distances from the centroids
};

// Two passes in double: centroids, then the centred cross-covariance (no cancellation far from the origin).
Moments moments(const MatchedPairs& pairs) {
  Moments m;
  const size_t n = pairs.reading_ids.size();
  for (size_t i = 0; i < n; ++i) {
    const double w = pairs.weights[static_cast<Index>(i)];
    m.w += w;
    m.positive += w > 0;
    m.mp += w * pairs.reading.col(pairs.reading_ids[i]).cast<double>();
    m.mq += w * pairs.reference.col(pairs.reference_ids[i]).cast<double>();
  }
  if (!(m.w > 0)) return m;
  m.mp /= m.w;
  m.mq /= m.w;
  double sp = 0, sq = 0;
  for (size_t i = 0; i < n; ++i) {
    const double w = pairs.weights[static_cast<Index>(i)];
    const Eigen::Vector3d p = pairs.reading.col(pairs.reading_ids[i]).cast<double>() - m.mp;
    const Eigen::Vector3d q = pairs.reference.col(pairs.reference_ids[i]).cast<double>() - m.mq;
    m.H.noalias() += (w * q) * p.transpose();
    sp += w * p.squaredNorm();
    sq += w * q.squaredNorm();
  }
  m.spread_p = std::sqrt(sp / m.w);
  m.spread_q = std::sqrt(sq / m.w);
  return m;
}

// A cloud whose spread is below float resolution of its coordinates is a single point.
bool coincident(double spread, const Eigen::Vector3d& centre) {
  return !(spread > 1e-6 * std::max(1.0, centre.norm()));
}

MinimizerResult with_rotation(const Eigen::Matrix3d& R, const Moments& m) {
  MinimizerResult r;
  r.delta.linear() = R;
  r.delta.translation() = m.mq - R * m.mp;  // t = mu_q - R mu_p (Umeyama 1991)
  return r;
}

// The rotation of the rigid problem (the similarity's is the same, Umeyama 1991), degenerate cases included.
MinimizerResult rigid_step(const Moments& m, double threshold) {
  if (coincident(m.spread_p, m.mp) || coincident(m.spread_q, m.mq)) {
    MinimizerResult r = with_rotation(Eigen::Matrix3d::Identity(), m);
    r.degenerate = true;
    r.degeneracy = "all matched points coincide: rotation (every axis) unobservable; translation only";
    return r;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  const Eigen::Matrix3d &U = svd.matrixU(), &V = svd.matrixV();
  if (m.positive < 3 || !(s(1) >= threshold * s(0))) {
    // H ~ s0 u0 v0^T: the smallest rotation taking the reading line v0 onto the reference line u0.
    MinimizerResult r = with_rotation(Eigen::Quaterniond::FromTwoVectors(V.col(0), U.col(0)).toRotationMatrix(), m);
    r.degenerate = true;
    char buf[64];
    std::snprintf(buf, sizeof buf, " (singular value ratio %.1e)", s(0) > 0 ? s(1) / s(0) : 0.0);
    r.degeneracy = (m.positive < 3 ? "fewer than 3 pairs with positive weight: " : "matched points collinear: ") +
                   describe_lost({U.col(0)}, "rotation", "about") + " unobservable" + buf + "; not updated";
    return r;
  }
  Eigen::Vector3d d(1, 1, (U * V.transpose()).determinant() < 0 ? -1 : 1);  // reflection fix (Umeyama 1991)
  return with_rotation(U * d.asDiagonal() * V.transpose(), m);
}

// s = tr(R^T H) / sum w |p - mp|^2, t = mq - s R mp (Umeyama 1991, Eq. 42 and 41); tr(R^T H) = tr(D S) there.
void add_scale(const Moments& m, MinimizerResult& r) {
  const double spread = m.w * m.spread_p * m.spread_p;
  if (coincident(m.spread_p, m.mp) || !(spread > 0)) return;  // a single point has no scale
  const double s = (r.delta.linear().transpose() * m.H).trace() / spread;
  if (!(s > 0) || !std::isfinite(s)) {
    r.degenerate = true;
    r.degeneracy = "the similarity's scale is not positive (opposed or degenerate pairs): scale not updated";
    return;
  }
  r.scale = s;
  r.delta.translation() = m.mq - s * (r.delta.linear() * m.mp);
}

}  // namespace

MinimizerResult procrustes_step(const MatchedPairs& pairs, double threshold, bool with_scale, const std::string& who) {
  check_pairs(pairs, who.c_str());
  const Moments m = moments(pairs);
  if (m.positive == 0 || !(m.w > 0)) {
    MinimizerResult r;
    r.degenerate = true;
    r.degeneracy = "no pair with a positive weight: transformation not updated";
    return r;
  }
  if (!m.H.allFinite() || !m.mp.allFinite() || !m.mq.allFinite())
    throw Error(who + ": non-finite point or weight among the matched pairs");
  MinimizerResult r = rigid_step(m, threshold);
  if (with_scale) add_scale(m, r);
  return r;
}

}  // namespace robicp
