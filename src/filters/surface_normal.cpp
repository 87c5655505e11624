#include "robicp/filters/surface_normal.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "robicp/filters/max_density.hpp"
#include "robicp/matching/kdtree.hpp"

namespace robicp {

namespace {

// PCA of one neighbourhood, with what libpointmatcher derives from it.
struct Pca {
  Eigen::Vector3f mean_offset = Eigen::Vector3f::Zero();  // neighbours' mean minus the point
  Eigen::Vector3f values = Eigen::Vector3f::Zero();       // covariance eigenvalues, ascending
  Eigen::Matrix3f vectors = Eigen::Matrix3f::Zero();      // their eigenvectors (columns); zero if degenerate
  float radius = 0;                                       // farthest neighbour from the mean
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();          // covariance (over n), unless only the density was needed
  bool degenerate = false;                                // covariance rank < 2: no surface
};

// Rank < 2 test as libpointmatcher's FullPivHouseholderQR rank (threshold 3 * float epsilon, relative).
bool rank_below_two(const Eigen::Vector3d& ascending) {
  return !(ascending[1] > 3.0 * std::numeric_limits<float>::epsilon() * ascending[2]);
}

// Eigen-decomposition of the covariance (double: computeDirect is closed form, float loses small eigenvalues).
void decompose(const Eigen::Matrix3f& cov, Pca& out) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov.cast<double>());
  out.degenerate = rank_below_two(solver.eigenvalues());
  if (out.degenerate) return;  // libpointmatcher leaves eigenvalues, eigenvectors and normal at zero
  out.values = solver.eigenvalues().cast<float>();
  out.vectors = solver.eigenvectors().cast<float>();
}

// What a neighbourhood's analysis needs: the density's inputs only (mean and radius), the density with its rank
// test (decided without the eigen-decomposition where a bound certifies it), or everything.
enum class Need { kDensity, kRank, kEigen };

// Rank >= 2 certified from the characteristic polynomial: with 0 <= l0 <= l1 <= l2, c2 = l0 l1 + l0 l2 + l1 l2
// <= 3 l1 l2 and l2 <= tr, so c2 > 9 eps tr^2 gives l1 > 3 eps l2 (rank_below_two is false); 18 eps leaves a margin
// far above the rounding of c2 and of the double eigenvalues (~1e-16 tr).
bool surely_rank_two(const Eigen::Matrix3f& covf) {
  const Eigen::Matrix3d c = covf.cast<double>();
  const double tr = c.trace();
  const double c2 = (c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0)) + (c(0, 0) * c(2, 2) - c(0, 2) * c(2, 0)) +
                    (c(1, 1) * c(2, 2) - c(1, 2) * c(2, 1));
  return c2 > 18.0 * std::numeric_limits<float>::epsilon() * tr * tr;
}

// Mean, covariance (over n) and radius of the n neighbours of point q, taken relative to q so float keeps its
// precision far from the origin. Two passes: exact centring, no cancellation.
Pca analyse(const Matrix3Xf& pts, Index q, const int* ids, int n, Need need) {
  Pca out;
  if (n == 0) {  // only a non-finite point has no neighbour, not even itself
    out.degenerate = true;
    return out;
  }
  const Eigen::Vector3f p = pts.col(q);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int j = 0; j < n; ++j) sum += pts.col(ids[j]) - p;
  out.mean_offset = sum / static_cast<float>(n);
  float r2 = 0;
  if (need == Need::kDensity) {  // no covariance
    for (int j = 0; j < n; ++j) r2 = std::max(r2, (pts.col(ids[j]) - p - out.mean_offset).squaredNorm());
    out.radius = std::sqrt(r2);
    return out;
  }
  Eigen::Matrix3f& cov = out.cov;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3f e = pts.col(ids[j]) - p - out.mean_offset;
    cov.noalias() += e * e.transpose();
    r2 = std::max(r2, e.squaredNorm());
  }
  out.radius = std::sqrt(r2);
  cov /= static_cast<float>(n);
  if (need == Need::kRank && surely_rank_two(cov)) return out;  // not degenerate; eigen left for later
  decompose(cov, out);
  return out;
}

// Moves the valid ids (>= 0) to the front, keeping their order; returns how many there are.
int compact(int* ids, int k) {
  int n = 0;
  for (int j = 0; j < k; ++j)
    if (ids[j] >= 0) ids[n++] = ids[j];
  std::fill(ids + n, ids + k, -1);
  return n;
}

// r^3 in double, rounded once (a float's square is exact in double): std::pow(r, 3) up to its last bit (no float
// density of 2e7 random radii differed), at a fraction of its cost (pow was 2 % of the filter).
double cube(float r) {
  const double r2 = static_cast<double>(r) * r;
  return r2 * r;
}

// The descriptors being produced, allocated once for the whole cloud.
struct Outputs {
  Matrix3Xf normals;
  Eigen::MatrixXf densities, eig_values, eig_vectors, mean_dists;

  Outputs(const SurfaceNormalOptions& o, Index n) {
    if (o.keep_normals) normals.resize(3, n);
    if (o.keep_densities) densities.resize(1, n);
    if (o.keep_eigen_values) eig_values.resize(3, n);
    if (o.keep_eigen_vectors) eig_vectors.resize(9, n);
    if (o.keep_mean_dist) mean_dists.resize(1, n);
  }

  // What the mean and radius give, with the rank test.
  void write_density(const SurfaceNormalOptions& o, Index i, const Pca& pca, int n) {
    // libpointmatcher: neighbours / volume of the sphere reaching the farthest one from their mean; 0 if degenerate.
    if (o.keep_densities)
      densities(0, i) = pca.degenerate ? 0.f : static_cast<float>(n / (4.0 / 3.0 * M_PI * cube(pca.radius)));
    // libpointmatcher marks degenerate points with the largest size_t.
    if (o.keep_mean_dist)
      mean_dists(0, i) = pca.degenerate ? static_cast<float>(SIZE_MAX) : pca.mean_offset.norm();
  }
  // What the eigen-decomposition gives.
  void write_eigen(const SurfaceNormalOptions& o, Index i, const Pca& pca) {
    if (o.keep_normals) normals.col(i) = pca.vectors.col(0);
    if (o.keep_eigen_values) eig_values.col(i) = pca.values;
    if (o.keep_eigen_vectors) eig_vectors.col(i) = Eigen::Map<const Eigen::Matrix<float, 9, 1>>(pca.vectors.data());
  }
};

// Each normal replaced by the mean of its neighbours' (itself included), flipped to agree with it, re-normalised
// (libpointmatcher's smoothNormals, computed from the unsmoothed normals so the result is order-independent).
Matrix3Xf smooth(const Matrix3Xf& normals, const int* ids, int k) {
  Matrix3Xf out(3, normals.cols());
  for (Index i = 0; i < normals.cols(); ++i) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int j = 0; j < k && ids[i * k + j] >= 0; ++j) {
      const auto nj = normals.col(ids[i * k + j]);
      sum += normals.col(i).dot(nj) > 0 ? Eigen::Vector3f(nj) : Eigen::Vector3f(-nj);
    }
    const float len = sum.norm();
    out.col(i) = len > 0 ? Eigen::Vector3f(sum / len) : sum;
  }
  return out;
}

// Uninitialised per-thread buffers for the neighbourhoods, kept between calls: a fresh 4 MB pair (25 k points,
// k = 20) cost ~18 % of the filter in zeroing and page faults (perf). Only buffers up to kKeep bytes are kept.
// One buffer per type and thread: a caller holds at most one of each at a time.
template <class T>
T* scratch(size_t n) {
  constexpr size_t kKeep = size_t(64) << 20;
  thread_local std::unique_ptr<T[]> kept;
  thread_local size_t kept_size = 0;
  thread_local std::unique_ptr<T[]> big;  // above kKeep: freed by the next call
  big.reset();
  if (n * sizeof(T) > kKeep) {
    big.reset(new T[n]);
    return big.get();
  }
  if (n > kept_size) {
    kept.reset(new T[n]);
    kept_size = n;
  }
  return kept.get();
}

}  // namespace

SurfaceNormalFilter::SurfaceNormalFilter(SurfaceNormalOptions options) : o_(options) {
  o_.knn = std::max(1, o_.knn);
}

void SurfaceNormalFilter::apply(PointCloud& cloud, Rng& rng) const { run(cloud, nullptr, rng); }

bool SurfaceNormalFilter::apply_fused(const DataFilter& next, PointCloud& cloud, Rng& rng) const {
  const auto* thin = dynamic_cast<const MaxDensityFilter*>(&next);
  if (thin == nullptr || !o_.keep_densities || o_.smooth_normals) return false;  // smoothing reads every normal
  run(cloud, thin, rng);
  return true;
}

// With `thin`, its decisions come from a first pass of densities, in point order as its apply makes them, and
// only the points it keeps get an eigen-decomposition (it drops 62 % of the indoor reference).
void SurfaceNormalFilter::run(PointCloud& cloud, const MaxDensityFilter* thin, Rng& rng) const {
  const Index n_pts = cloud.size();
  const int k = o_.knn;
  const bool eigen = o_.keep_normals || o_.keep_eigen_values || o_.keep_eigen_vectors;
  const float max_d2 = std::isinf(o_.max_dist) ? o_.max_dist : o_.max_dist * o_.max_dist;
  const KdTree tree(cloud.points, kTreeLeaf);
  int* ids = scratch<int>(static_cast<size_t>(k * n_pts));  // every neighbourhood: smoothing and matchedIds use them
  float* d2 = scratch<float>(static_cast<size_t>(k * n_pts));
  tree.knn_all(k, ids, d2, max_d2);
  Outputs out(o_, n_pts);
  const Need first = !eigen ? Need::kDensity : thin != nullptr ? Need::kRank : Need::kEigen;
  std::vector<Index> kept;
  if (thin != nullptr) kept.reserve(static_cast<size_t>(n_pts));
  Eigen::Matrix3f* covs = first == Need::kRank ? scratch<Eigen::Matrix3f>(static_cast<size_t>(n_pts)) : nullptr;
  for (Index i = 0; i < n_pts; ++i) {
    int* nn = ids + i * k;
    const int n = compact(nn, k);
    const Pca pca = analyse(cloud.points, i, nn, n, first);
    out.write_density(o_, i, pca, n);
    if (first == Need::kEigen) out.write_eigen(o_, i, pca);
    if (covs != nullptr) covs[i] = pca.cov;
    if (thin != nullptr && thin->keeps(out.densities(0, i), rng)) kept.push_back(i);
  }
  if (covs != nullptr)
    for (const Index i : kept) {  // a point without neighbours has a zero covariance: degenerate, as in analyse
      Pca pca;
      decompose(covs[i], pca);
      out.write_eigen(o_, i, pca);
    }
  if (o_.keep_normals) cloud.normals = o_.smooth_normals ? smooth(out.normals, ids, k) : std::move(out.normals);
  if (o_.keep_densities) cloud.set_descriptor("densities", std::move(out.densities));
  if (o_.keep_eigen_values) cloud.set_descriptor("eigValues", std::move(out.eig_values));
  if (o_.keep_eigen_vectors) cloud.set_descriptor("eigVectors", std::move(out.eig_vectors));
  if (o_.keep_mean_dist) cloud.set_descriptor("meanDists", std::move(out.mean_dists));
  if (o_.keep_matched_ids)
    cloud.set_descriptor("matchedIds", Eigen::Map<const Eigen::MatrixXi>(ids, k, n_pts).cast<float>());
  if (thin != nullptr && static_cast<Index>(kept.size()) != n_pts) cloud.select(kept);
}

ModuleSpec SurfaceNormalFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"SurfaceNormalDataPointsFilter",
          "Normals (smallest-eigenvalue eigenvector) and other statistics from each point's k nearest neighbours",
          {int_param("knn", 5, "number of nearest neighbours, the point itself included", 3, 2147483647),
           double_param("maxDist", inf, "maximum distance of a neighbour (m)", 0, inf),
           double_param("epsilon", 0, "approximation of the neighbour search (robicp's is exact)", 0, inf),
           bool_param("keepNormals", true, "add the normals"),
           bool_param("keepDensities", false, "add 'densities': neighbours per m^3"),
           bool_param("keepEigenValues", false, "add 'eigValues' (3, ascending)"),
           bool_param("keepEigenVectors", false, "add 'eigVectors' (9, column after column)"),
           bool_param("keepMatchedIds", false, "add 'matchedIds': the neighbours' indices (knn)"),
           bool_param("keepMeanDist", false, "add 'meanDists': distance from the point to its neighbours' mean"),
           bool_param("sortEigen", false, "sort eigenvalues ascending (always the case here)"),
           bool_param("smoothNormals", false, "average each normal with its neighbours'")}};
}

std::unique_ptr<DataFilter> SurfaceNormalFilter::create(const Params& p) {
  SurfaceNormalOptions o;
  o.knn = static_cast<int>(p.get_int("knn"));
  o.max_dist = static_cast<float>(p.get_double("maxDist"));
  o.epsilon = static_cast<float>(p.get_double("epsilon"));
  o.keep_normals = p.get_bool("keepNormals");
  o.keep_densities = p.get_bool("keepDensities");
  o.keep_eigen_values = p.get_bool("keepEigenValues");
  o.keep_eigen_vectors = p.get_bool("keepEigenVectors");
  o.keep_matched_ids = p.get_bool("keepMatchedIds");
  o.keep_mean_dist = p.get_bool("keepMeanDist");
  o.sort_eigen = p.get_bool("sortEigen");
  o.smooth_normals = p.get_bool("smoothNormals");
  return std::make_unique<SurfaceNormalFilter>(o);
}

}  // namespace robicp
