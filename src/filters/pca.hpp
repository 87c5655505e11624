#pragma once
// PCA of a neighbourhood (mean, covariance, eigen-decomposition, radius), shared by the filters that describe
// a point's neighbours (SurfaceNormal, Gestalt) or a box of points (SamplingSurfaceNormal, Elipsoids).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/registry.hpp"

namespace robicp {

struct Pca {
  Eigen::Vector3f mean_offset = Eigen::Vector3f::Zero();  // neighbours' mean minus the origin given
  Eigen::Vector3f values = Eigen::Vector3f::Zero();       // covariance eigenvalues, ascending
  Eigen::Matrix3f vectors = Eigen::Matrix3f::Zero();      // their eigenvectors (columns); zero if degenerate
  float radius = 0;                                       // farthest neighbour from the mean
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();          // covariance (see analyse_points, scatter_points)
  bool degenerate = false;                                // covariance rank < 2: no surface
};

// Eigen-decomposition of the covariance into out.values / out.vectors, or out.degenerate (rank < 2, the test of
// libpointmatcher's FullPivHouseholderQR rank) with both left at zero.
void decompose(const Eigen::Matrix3f& cov, Pca& out);

// True where the characteristic polynomial alone proves rank >= 2 (decompose would not find it degenerate).
bool surely_rank_two(const Eigen::Matrix3f& cov);

// A 3x3 matrix as a 9-vector, column after column (libpointmatcher's eigVectors and covariance layout).
inline Eigen::Matrix<float, 9, 1> flat(const Eigen::Matrix3f& m) {
  return Eigen::Map<const Eigen::Matrix<float, 9, 1>>(m.data());
}

// What an analysis needs: the density's inputs only (mean and radius), the density with its rank test (decided
// without the eigen-decomposition where surely_rank_two certifies it), or everything.
enum class Need { kDensity, kRank, kEigen };

// Mean, radius and, if `with_scatter`, the scatter sum (p - mean)(p - mean)^T (unnormalised, as libpointmatcher's
// Elipsoids and Gestalt) in out.cov, of the n points at(0) .. at(n-1), taken relative to `origin` (a point among
// them) so float keeps its precision far from the coordinate origin. Two passes: exact centring.
template <class PointAt>
Pca scatter_points(PointAt at, int n, const Eigen::Vector3f& origin, bool with_scatter) {
  Pca out;
  if (n == 0) {  // only a non-finite point has no neighbour, not even itself
    out.degenerate = true;
    return out;
  }
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int j = 0; j < n; ++j) sum += at(j) - origin;
  out.mean_offset = sum / static_cast<float>(n);
  float r2 = 0;
  if (!with_scatter) {
    for (int j = 0; j < n; ++j) r2 = std::max(r2, (at(j) - origin - out.mean_offset).squaredNorm());
    out.radius = std::sqrt(r2);
    return out;
  }
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3f e = at(j) - origin - out.mean_offset;
    out.cov.noalias() += e * e.transpose();
    r2 = std::max(r2, e.squaredNorm());
  }
  out.radius = std::sqrt(r2);
  return out;
}

// As scatter_points, with the covariance over n and what `need` asks of its decomposition.
template <class PointAt>
Pca analyse_points(PointAt at, int n, const Eigen::Vector3f& origin, Need need) {
  Pca out = scatter_points(at, n, origin, need != Need::kDensity);
  if (out.degenerate || need == Need::kDensity) return out;
  out.cov /= static_cast<float>(n);
  if (need == Need::kRank && surely_rank_two(out.cov)) return out;  // not degenerate; eigen left for later
  decompose(out.cov, out);
  return out;
}

// n points per volume of the sphere reaching the farthest one from their mean (libpointmatcher's density).
// r^3 in double, rounded once (a float's square is exact in double): std::pow(r, 3) up to its last bit (no float
// density of 2e7 random radii differed), at a fraction of its cost (pow was 2 % of the filter).
inline float sphere_density(int n, float radius) {
  const double r2 = static_cast<double>(radius) * radius;
  return static_cast<float>(n / (4.0 / 3.0 * M_PI * (r2 * radius)));
}

// The descriptors a PCA gives, one column per point, as the keep* switches of `Options` (SurfaceNormalOptions,
// SamplingSurfaceNormalOptions) ask, under libpointmatcher's names.
template <class Options>
struct PcaDescriptors {
  const Options& o;
  Matrix3Xf normals;
  Eigen::MatrixXf densities, eig_values, eig_vectors;

  PcaDescriptors(const Options& options, Index n) : o(options) {
    if (o.keep_normals) normals.resize(3, n);
    if (o.keep_densities) densities.resize(1, n);
    if (o.keep_eigen_values) eig_values.resize(3, n);
    if (o.keep_eigen_vectors) eig_vectors.resize(9, n);
  }
  // What the eigen-decomposition gives: the normal (smallest eigenvalue's vector), eigenvalues and -vectors.
  void write_eigen(Index i, const Pca& pca) {
    if (o.keep_normals) normals.col(i) = pca.vectors.col(0);
    if (o.keep_eigen_values) eig_values.col(i) = pca.values;
    if (o.keep_eigen_vectors) eig_vectors.col(i) = flat(pca.vectors);
  }
  void move_into(PointCloud& cloud) {
    if (o.keep_normals) cloud.normals = std::move(normals);
    if (o.keep_densities) cloud.set_descriptor("densities", std::move(densities));
    if (o.keep_eigen_values) cloud.set_descriptor("eigValues", std::move(eig_values));
    if (o.keep_eigen_vectors) cloud.set_descriptor("eigVectors", std::move(eig_vectors));
  }
};

// The parameters keepNormals, keepDensities, keepEigenValues, keepEigenVectors (in that order).
std::vector<ParamSpec> pca_switch_params(const std::string& densities_doc);

template <class Options>
void read_pca_switches(const Params& p, Options& o) {
  o.keep_normals = p.get_bool("keepNormals");
  o.keep_densities = p.get_bool("keepDensities");
  o.keep_eigen_values = p.get_bool("keepEigenValues");
  o.keep_eigen_vectors = p.get_bool("keepEigenVectors");
}

}  // namespace robicp
