// PointToPointErrorMinimizer: weighted closed form of min sum w |R p + t - q|^2 (Umeyama 1991; paper Eq. 3).
#include "robicp/minimizers/point_to_point.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cstdio>

#include "observable_solve.hpp"
#include "pair_checks.hpp"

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

}  // namespace

PointToPointErrorMinimizer::PointToPointErrorMinimizer(double degeneracy_threshold)
    : threshold_(degeneracy_threshold) {}

ModuleSpec PointToPointErrorMinimizer::spec() {
  return {"PointToPointErrorMinimizer",
          "Point-to-point error |Rp+t-q|, weighted closed form (Umeyama 1991); collinear or too few points are "
          "reported and the rotation about the line is left unchanged",
          {double_param("degeneracyThreshold", 1e-3,
                        "Points count as collinear when the second singular value of the weighted cross-covariance "
                        "is below this fraction of the first",
                        0, 1, false, true)}};
}

std::unique_ptr<ErrorMinimizer> PointToPointErrorMinimizer::create(const Params& p) {
  return std::make_unique<PointToPointErrorMinimizer>(p.get_double("degeneracyThreshold"));
}

MinimizerResult PointToPointErrorMinimizer::solve(const MatchedPairs& pairs) const {
  check_pairs(pairs, "PointToPointErrorMinimizer");
  const Moments m = moments(pairs);
  if (m.positive == 0 || !(m.w > 0)) {
    MinimizerResult r;
    r.degenerate = true;
    r.degeneracy = "no pair with a positive weight: transformation not updated";
    return r;
  }
  if (!m.H.allFinite() || !m.mp.allFinite() || !m.mq.allFinite())
    throw Error(name() + ": non-finite point or weight among the matched pairs");
  if (coincident(m.spread_p, m.mp) || coincident(m.spread_q, m.mq)) {
    MinimizerResult r = with_rotation(Eigen::Matrix3d::Identity(), m);
    r.degenerate = true;
    r.degeneracy = "all matched points coincide: rotation (every axis) unobservable; translation only";
    return r;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  const Eigen::Matrix3d &U = svd.matrixU(), &V = svd.matrixV();
  if (m.positive < 3 || !(s(1) >= threshold_ * s(0))) {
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

}  // namespace robicp
