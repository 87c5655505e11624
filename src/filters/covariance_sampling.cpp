#include "robicp/filters/covariance_sampling.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "keep_if.hpp"
#include "util/descriptors.hpp"

namespace robicp {

namespace {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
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

// The first `m` ids by decreasing |proj|, ties by index: what libpointmatcher's stable sort puts first.
std::vector<Index> top_ids(const Eigen::RowVectorXd& proj, size_t m, std::vector<std::pair<double, Index>>& key) {
  key.resize(static_cast<size_t>(proj.size()));
  for (Index i = 0; i < proj.size(); ++i) key[i] = {std::isnan(proj[i]) ? 0.0 : -std::abs(proj[i]), i};  // NaN: no order
  const auto mid = key.begin() + static_cast<std::ptrdiff_t>(m);
  std::nth_element(key.begin(), mid, key.end());  // then a sort of the first m: faster than a partial_sort's heap
  std::sort(key.begin(), mid);
  std::vector<Index> ids(m);
  for (size_t j = 0; j < m; ++j) ids[j] = key[j].second;
  return ids;
}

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
  Matrix6Xd proj(6, n);  // row k: v_i . x_k
  for (Index i = 0; i < n; ++i) proj.col(i) = basis_t * v(i);
  // A list is consumed by its own picks and by skipping points picked from others: 2 nbSample at most.
  const size_t m = static_cast<size_t>(std::min<Index>(n, 2 * nb_sample_));
  std::array<std::vector<Index>, 6> list;
  std::array<size_t, 6> head{};
  std::vector<std::pair<double, Index>> key;
  for (int k = 0; k < 6; ++k) list[k] = top_ids(proj.row(k), m, key);
  std::array<double, 6> total{};  // sum of squared magnitudes constraining each eigenvector
  std::vector<bool> picked(static_cast<size_t>(n), false);
  std::vector<Index> keep;
  keep.reserve(static_cast<size_t>(nb_sample_));
  for (Index s = 0; s < nb_sample_; ++s) {
    const int k = static_cast<int>(std::min_element(total.begin(), total.end()) - total.begin());
    while (picked[list[k][head[k]]]) ++head[k];
    const Index id = list[k][head[k]++];
    picked[id] = true;
    keep.push_back(id);
    for (int j = 0; j < 6; ++j) total[j] += proj(j, id) * proj(j, id);
  }
  keep_ids(cloud, std::move(keep));  // in the cloud's order (libpointmatcher's column swaps scramble it)
}

ModuleSpec CovarianceSamplingFilter::spec() {
  return {"CovarianceSamplingDataPointsFilter",
          "Subsampling: nbSample geometrically stable points (covariance sampling, Gelfand 2003); needs normals",
          {int_param("nbSample", 5000, "number of points to keep", 1, 4294967295.0),
           int_param("torqueNorm", 1, "torque scale L: 0 none (L = 1), 1 mean distance to the centroid, 2 half the "
                     "largest bounding-box side", 0, 2)}};
}

std::unique_ptr<DataFilter> CovarianceSamplingFilter::create(const Params& p) {
  return std::make_unique<CovarianceSamplingFilter>(static_cast<Index>(p.get_int("nbSample")),
                                                    static_cast<TorqueNorm>(p.get_int("torqueNorm")));
}

}  // namespace robicp
