#include "robicp/filters/covariance_sampling.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <vector>

#include "keep_if.hpp"
#include "util/descriptors.hpp"

namespace robicp {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The torque scale L of the chosen normalisation.
double torque_length(const Matrix3Xf& pts, const Eigen::Vector3d& centre, TorqueNorm norm) {
  double L = 1;
  if (norm == TorqueNorm::Average) {
    L = 0;
    for (Index i = 0; i < pts.cols(); ++i) L += (pts.col(i).cast<double>() - centre).norm();
    L /= static_cast<double>(pts.cols());
  } else if (norm == TorqueNorm::Max) {
    L = (pts.rowwise().maxCoeff() - pts.rowwise().minCoeff()).cast<double>().maxCoeff() / 2;
  }
  return L > 0 ? L : 1;  // all points at one place: no torque to scale
}

// The constraint of point i on (rotation, translation): v_i = [(p_i - c) x n_i / L; n_i] (Gelfand et al. 2003,
// Eq. 4).
struct Constraints {
  const Matrix3Xf& pts;
  const Matrix3Xf& normals;
  Eigen::Vector3d centre;
  double inv_L;
  Vector6d operator()(Index i) const {
    const Eigen::Vector3d n = normals.col(i).cast<double>();
    Vector6d v;
    v << inv_L * (pts.col(i).cast<double>() - centre).cross(n), n;
    return v;
  }
};

Constraints constraints(const Matrix3Xf& pts, const Matrix3Xf& normals, TorqueNorm norm) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (Index i = 0; i < pts.cols(); ++i) centre += pts.col(i).cast<double>();
  centre /= static_cast<double>(pts.cols());
  return {pts, normals, centre, 1 / torque_length(pts, centre, norm)};
}

// The ids by decreasing |v_i . x_k|, ties by index (libpointmatcher's stable sort), taken from the top. A heap,
// as the picks use only the first few entries of each list, of 8-byte keys, as its memory is most of the cost.
class Ranking {
 public:
  void reserve(Index n) { key_.reserve(static_cast<size_t>(n)); }
  // The key orders by magnitude (in float, libpointmatcher's precision; NaN as 0), then by index.
  void add(double proj, Index i) {
    const float m = std::isnan(proj) ? 0.f : static_cast<float>(std::abs(proj));
    std::uint32_t bits;
    std::memcpy(&bits, &m, sizeof bits);  // a non-negative float's bits grow with it
    key_.push_back(static_cast<std::uint64_t>(~bits) << 32 | static_cast<std::uint32_t>(i));
  }
  void build() { std::make_heap(key_.begin(), key_.end(), std::greater<>()); }
  // The first id not yet picked (one always is left: fewer than N points are picked).
  Index next(const std::vector<bool>& picked) {
    for (;;) {
      std::pop_heap(key_.begin(), key_.end(), std::greater<>());
      const Index id = static_cast<Index>(key_.back() & 0xFFFFFFFFu);
      key_.pop_back();
      if (!picked[id]) return id;
    }
  }

 private:
  std::vector<std::uint64_t> key_;  // smallest on top
};

}  // namespace

void CovarianceSamplingFilter::apply(PointCloud& cloud, Rng&) const {
  const Matrix3Xf& normals = require_normals(cloud, name());
  const Index n = cloud.size();
  if (nb_sample_ >= n) return;
  const Constraints v = constraints(cloud.points, normals, norm_);
  Matrix6d cov = Matrix6d::Zero();
  for (Index i = 0; i < n; ++i) cov.selfadjointView<Eigen::Lower>().rankUpdate(v(i));
  // The covariance is symmetric: eigenvectors in increasing eigenvalue order (libpointmatcher's general
  // EigenSolver leaves the order unspecified, which only matters for ties between the totals below).
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(cov, Eigen::ComputeEigenvectors);
  const Matrix6d basis_t = eig.eigenvectors().transpose();
  std::array<Ranking, 6> lists;
  for (Ranking& l : lists) l.reserve(n);
  for (Index i = 0; i < n; ++i) {
    const Vector6d proj = basis_t * v(i);  // v_i . x_k
    for (int k = 0; k < 6; ++k) lists[k].add(proj[k], i);
  }
  for (Ranking& l : lists) l.build();
  std::array<double, 6> total{};  // sum of squared magnitudes constraining each eigenvector
  std::vector<bool> picked(static_cast<size_t>(n), false);
  std::vector<Index> keep;
  keep.reserve(static_cast<size_t>(nb_sample_));
  for (Index s = 0; s < nb_sample_; ++s) {
    const int k = static_cast<int>(std::min_element(total.begin(), total.end()) - total.begin());
    const Index id = lists[k].next(picked);
    picked[id] = true;
    keep.push_back(id);
    const Vector6d proj = basis_t * v(id);
    for (int j = 0; j < 6; ++j) total[j] += proj[j] * proj[j];
  }
  keep_ids(cloud, std::move(keep));  // in the cloud's order (libpointmatcher's column swaps scramble it)
}

ModuleSpec CovarianceSamplingFilter::spec() {
  return {"CovarianceSamplingDataPointsFilter",
          "Subsampling: nbSample geometrically stable points (covariance sampling, Gelfand 2003); needs normals",
          {int_param("nbSample", 5000, "number of points to keep", 1, 4294967295.0),
           int_param("torqueNorm", 1,
                     "torque scale L: 0 none (L = 1), 1 mean distance to the centroid, 2 half the "
                     "largest bounding-box side",
                     0, 2)}};
}

std::unique_ptr<DataFilter> CovarianceSamplingFilter::create(const Params& p) {
  return std::make_unique<CovarianceSamplingFilter>(static_cast<Index>(p.get_int("nbSample")),
                                                    static_cast<TorqueNorm>(p.get_int("torqueNorm")));
}

}  // namespace robicp
