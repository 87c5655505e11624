#include "robicp/filters/surface_normal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "pca.hpp"
#include "robicp/filters/max_density.hpp"
#include "robicp/matching/kdtree.hpp"
#include "util/parallel.hpp"

namespace robicp {

namespace {

// The PCA of the n neighbours ids[0 .. n-1] of point q, relative to q.
Pca analyse(const Matrix3Xf& pts, Index q, const int* ids, int n, Need need) {
  return analyse_points([&](int j) { return pts.col(ids[j]); }, n, pts.col(q), need);
}

// Moves the valid ids (>= 0) to the front, keeping their order; returns how many there are.
int compact(int* ids, int k) {
  int n = 0;
  for (int j = 0; j < k; ++j)
    if (ids[j] >= 0) ids[n++] = ids[j];
  std::fill(ids + n, ids + k, -1);
  return n;
}

// The descriptors being produced, allocated once for the whole cloud.
struct Outputs : PcaDescriptors<SurfaceNormalOptions> {
  Eigen::MatrixXf mean_dists;

  Outputs(const SurfaceNormalOptions& options, Index n) : PcaDescriptors(options, n) {
    if (o.keep_mean_dist) mean_dists.resize(1, n);
  }
  // What the mean and radius give, with the rank test.
  void write_density(Index i, const Pca& pca, int n) {
    // libpointmatcher: neighbours / volume of the sphere reaching the farthest one from their mean; 0 if degenerate.
    if (o.keep_densities) densities(0, i) = pca.degenerate ? 0.f : sphere_density(n, pca.radius);
    // libpointmatcher marks degenerate points with the largest size_t.
    if (o.keep_mean_dist) mean_dists(0, i) = pca.degenerate ? static_cast<float>(SIZE_MAX) : pca.mean_offset.norm();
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
constexpr Index kChunk = 1024;  // points per chunk of the per-point passes (util/parallel.hpp)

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
  parallel_ranges(n_pts, kChunk, [&](Index begin, Index end) {  // each point's own columns: any thread order
    for (Index i = begin; i < end; ++i) {
      int* nn = ids + i * k;
      const int n = compact(nn, k);
      const Pca pca = analyse(cloud.points, i, nn, n, first);
      out.write_density(i, pca, n);
      if (first == Need::kEigen) out.write_eigen(i, pca);
      if (covs != nullptr) covs[i] = pca.cov;
    }
  });
  if (thin != nullptr)  // its random draws in point order, as its apply makes them
    for (Index i = 0; i < n_pts; ++i)
      if (thin->keeps(out.densities(0, i), rng)) kept.push_back(i);
  if (covs != nullptr)
    parallel_ranges(static_cast<Index>(kept.size()), kChunk, [&](Index begin, Index end) {
      for (Index j = begin; j < end; ++j) {  // no neighbours: a zero covariance, degenerate, as in analyse
        const Index i = kept[static_cast<size_t>(j)];
        Pca pca;
        decompose(covs[i], pca);
        out.write_eigen(i, pca);
      }
    });
  if (o_.keep_normals && o_.smooth_normals) out.normals = smooth(out.normals, ids, k);
  out.move_into(cloud);
  if (o_.keep_mean_dist) cloud.set_descriptor("meanDists", std::move(out.mean_dists));
  if (o_.keep_matched_ids)
    cloud.set_descriptor("matchedIds", Eigen::Map<const Eigen::MatrixXi>(ids, k, n_pts).cast<float>());
  if (thin != nullptr && static_cast<Index>(kept.size()) != n_pts) cloud.select(kept);
}

ModuleSpec SurfaceNormalFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<ParamSpec> params = {
      int_param("knn", 5, "number of nearest neighbours, the point itself included", 3, 2147483647),
      double_param("maxDist", inf, "maximum distance of a neighbour (m)", 0, inf),
      double_param("epsilon", 0, "approximation of the neighbour search (robicp's is exact)", 0, inf)};
  for (ParamSpec& switch_param : pca_switch_params("neighbours per m^3")) params.push_back(std::move(switch_param));
  params.push_back(bool_param("keepMatchedIds", false, "add 'matchedIds': the neighbours' indices (knn)"));
  params.push_back(
      bool_param("keepMeanDist", false, "add 'meanDists': distance from the point to its neighbours' mean"));
  params.push_back(bool_param("sortEigen", false, "sort eigenvalues ascending (always the case here)"));
  params.push_back(bool_param("smoothNormals", false, "average each normal with its neighbours'"));
  return {"SurfaceNormalDataPointsFilter",
          "Normals (smallest-eigenvalue eigenvector) and other statistics from each point's k nearest neighbours",
          std::move(params)};
}

std::unique_ptr<DataFilter> SurfaceNormalFilter::create(const Params& p) {
  SurfaceNormalOptions o;
  o.knn = static_cast<int>(p.get_int("knn"));
  o.max_dist = static_cast<float>(p.get_double("maxDist"));
  o.epsilon = static_cast<float>(p.get_double("epsilon"));
  read_pca_switches(p, o);
  o.keep_matched_ids = p.get_bool("keepMatchedIds");
  o.keep_mean_dist = p.get_bool("keepMeanDist");
  o.sort_eigen = p.get_bool("sortEigen");
  o.smooth_normals = p.get_bool("smoothNormals");
  return std::make_unique<SurfaceNormalFilter>(o);
}

}  // namespace robicp
