#include "robicp/filters/elipsoids.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "box_split.hpp"
#include "pca.hpp"

namespace robicp {

namespace {

// Planarity, cylindricality and sphericality from the eigenvalues normalised by their sum, largest first
// (libpointmatcher's shape matrix [0 2 -2; 1 -1 0; 0 0 3]). libpointmatcher applies it to EigenSolver's
// unordered eigenvalues; here they are ordered as the definitions of P, C and S need.
Eigen::Vector3f shapes_of(const Eigen::Vector3f& ascending) {
  const Eigen::Vector3f l = Eigen::Vector3f(ascending[2], ascending[1], ascending[0]) / ascending.sum();
  return {2 * (l[1] - l[2]), l[0] - l[1], 3 * l[2]};
}

// The descriptors being produced, one column per input point; only the kept points' columns are read.
struct Surfels {
  Matrix3Xf normals, centres, eig_values, means, shapes;
  Eigen::MatrixXf densities, eig_vectors, covariance, weights, ids, xs, ys, zs, nn;

  Surfels(const ElipsoidsOptions& o, Index n) {
    if (o.sampling_method == 1) centres.resize(3, n);
    if (o.keep_normals) normals.resize(3, n);
    if (o.keep_densities) densities.resize(1, n);
    if (o.keep_eigen_values) eig_values.resize(3, n);
    if (o.keep_eigen_vectors) eig_vectors.resize(9, n);
    if (o.keep_covariances) covariance.resize(9, n);
    if (o.keep_weights) weights.resize(1, n);
    if (o.keep_means) means.resize(3, n);
    if (o.keep_shapes) shapes.resize(3, n);
    if (o.keep_indices) {
      ids.resize(o.knn, n), xs.resize(o.knn, n), ys.resize(o.knn, n), zs.resize(o.knn, n);
      nn.resize(1, n);
    }
  }

  // Point k takes the descriptors of its box, the points box[0, n) of mean `mean` and scatter s.
  void write(const ElipsoidsOptions& o, Index k, const Pca& s, const Eigen::Vector3f& mean, const BoxItem* box,
             int n) {
    if (o.keep_normals) normals.col(k) = s.vectors.col(0);
    if (o.keep_densities) densities(0, k) = sphere_density(n, s.radius);
    if (o.keep_eigen_values) eig_values.col(k) = s.values;
    if (o.keep_eigen_vectors) eig_vectors.col(k) = flat(s.vectors);
    if (o.keep_covariances) covariance.col(k) = flat(s.cov);
    if (o.keep_weights) weights(0, k) = static_cast<float>(n);
    if (o.keep_means) means.col(k) = mean;
    if (o.keep_shapes) shapes.col(k) = shapes_of(s.values);
    if (!o.keep_indices) return;
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    for (int j = 0; j < o.knn; ++j) {  // a box of fewer than knn points: id -1, coordinates NaN
      const bool in = j < n;
      ids(j, k) = in ? static_cast<float>(box[j].id) : -1.f;
      xs(j, k) = in ? box[j].p.x() : nan;
      ys(j, k) = in ? box[j].p.y() : nan;
      zs(j, k) = in ? box[j].p.z() : nan;
    }
    nn(0, k) = static_cast<float>(n);
  }

  void store(const ElipsoidsOptions& o, const std::vector<Index>& keep, PointCloud& cloud) const {
    const auto put = [&](const char* name, const auto& m) { cloud.set_descriptor(name, m(Eigen::all, keep)); };
    if (o.sampling_method == 1) cloud.points = centres(Eigen::all, keep);
    if (o.keep_normals) cloud.normals = normals(Eigen::all, keep);
    if (o.keep_densities) put("densities", densities);
    if (o.keep_eigen_values) put("eigValues", eig_values);
    if (o.keep_eigen_vectors) put("eigVectors", eig_vectors);
    if (o.keep_covariances) put("covariance", covariance);
    if (o.keep_weights) put("weights", weights);
    if (o.keep_means) put("means", means);
    if (o.keep_shapes) put("shapes", shapes);
    if (o.keep_indices)
      put("pointIds", ids), put("pointX", xs), put("pointY", ys), put("pointZ", zs), put("numOfNN", nn);
  }
};

// Column `to` of m becomes the mean of its columns box[0, n) (samplingMethod 1 with averageExistingDescriptors).
template <class M>
void average_into(M& m, Index to, const BoxItem* box, int n) {
  if (m.cols() == 0) return;
  Eigen::VectorXf sum = Eigen::VectorXf::Zero(m.rows());
  for (int j = 0; j < n; ++j) sum += m.col(box[j].id);
  m.col(to) = sum / static_cast<float>(n);
}

float largest_extent(const BoxItem* box, int n) {
  Eigen::Vector3f lo = box[0].p, hi = lo;
  for (int j = 1; j < n; ++j) lo = lo.cwiseMin(box[j].p), hi = hi.cwiseMax(box[j].p);
  return (hi - lo).maxCoeff();
}

}  // namespace

bool ElipsoidsFilter::needs_eigen() const {
  return o_.keep_normals || o_.keep_eigen_values || o_.keep_eigen_vectors || o_.keep_covariances || o_.keep_shapes ||
         o_.min_planarity > 0;
}

void ElipsoidsFilter::apply(PointCloud& cloud, Rng& rng) const {
  const Index n_pts = cloud.size();
  if (n_pts == 0) return;
  Surfels out(o_, n_pts);
  std::vector<Index> keep;
  std::vector<BoxItem> items = box_items(cloud.points, false);
  const bool average = o_.sampling_method == 1 && o_.average_existing_descriptors;
  split_boxes(items, o_.knn, [&](int first, int last) {
    const BoxItem* box = items.data() + first;
    const int n = last - first;
    // A cloud carries no times: a box's time spread is 0, as libpointmatcher's for a cloud without times.
    if (largest_extent(box, n) > o_.max_box_dim || 0.0 > o_.max_time_window) return;
    Pca s = scatter_points([box](int j) { return box[j].p; }, n, box[0].p, true);
    if (needs_eigen()) decompose(s.cov, s);
    if (s.degenerate) return;
    const Eigen::Vector3f mean = box[0].p + s.mean_offset;
    if (o_.min_planarity > 0 && shapes_of(s.values)[0] < o_.min_planarity) return;
    if (o_.sampling_method == 0) {
      for (int j = 0; j < n; ++j)
        if (rng.uniform() < o_.ratio) keep.push_back(box[j].id), out.write(o_, box[j].id, s, mean, box, n);
      return;
    }
    const Index k = box[0].id;
    keep.push_back(k);
    out.centres.col(k) = mean;
    out.write(o_, k, s, mean, box, n);
    if (!average) return;
    for (auto& [name, d] : cloud.descriptors) average_into(d, k, box, n);
    if (!o_.keep_normals && cloud.has_normals()) average_into(cloud.normals, k, box, n);
  });
  std::sort(keep.begin(), keep.end());
  cloud.select(keep);
  out.store(o_, keep, cloud);
}

ModuleSpec ElipsoidsFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"ElipsoidsDataPointsFilter",
          "Surfels: boxes of at most knn points (median cuts), each described by its mean, scatter and normal",
          {double_param("ratio", 0.5, "samplingMethod 0: probability of keeping a point", 0.0000001, 0.9999999),
           int_param("knn", 7, "most points in a box; a larger box is cut in two", 3, 2147483647),
           int_param("samplingMethod", 0, "0: keep points with probability ratio; 1: one point per box", 0, 1),
           double_param("maxBoxDim", inf, "boxes with a longer side are dropped (m)"),
           bool_param("averageExistingDescriptors", true, "samplingMethod 1: average the box's descriptors"),
           double_param("maxTimeWindow", inf, "most time spread in a box (clouds here carry no times)"),
           double_param("minPlanarity", 0, "boxes of lower planarity 2 (l2 - l3) / sum are dropped"),
           bool_param("keepNormals", true, "set the normals (smallest-eigenvalue eigenvector of the box)"),
           bool_param("keepDensities", false, "add 'densities': points per m^3 of the box's sphere"),
           bool_param("keepEigenValues", false, "add 'eigValues' (3, ascending, of the scatter)"),
           bool_param("keepEigenVectors", false, "add 'eigVectors' (9, column after column)"),
           bool_param("keepMeans", false, "add 'means' (3): the box's mean"),
           bool_param("keepCovariances", false, "add 'covariance' (9): the box's scatter, unnormalised"),
           bool_param("keepWeights", false, "add 'weights': the number of points in the box"),
           bool_param("keepShapes", false, "add 'shapes' (3): planarity, cylindricality, sphericality"),
           bool_param("keepIndices", false, "add 'pointIds', 'pointX', 'pointY', 'pointZ' (knn) and 'numOfNN'")}};
}

std::unique_ptr<DataFilter> ElipsoidsFilter::create(const Params& p) {
  ElipsoidsOptions o;
  o.ratio = p.get_double("ratio");
  o.knn = static_cast<int>(p.get_int("knn"));
  o.sampling_method = static_cast<int>(p.get_int("samplingMethod"));
  o.max_box_dim = static_cast<float>(p.get_double("maxBoxDim"));
  o.average_existing_descriptors = p.get_bool("averageExistingDescriptors");
  o.max_time_window = p.get_double("maxTimeWindow");
  o.min_planarity = static_cast<float>(p.get_double("minPlanarity"));
  o.keep_normals = p.get_bool("keepNormals");
  o.keep_densities = p.get_bool("keepDensities");
  o.keep_eigen_values = p.get_bool("keepEigenValues");
  o.keep_eigen_vectors = p.get_bool("keepEigenVectors");
  o.keep_means = p.get_bool("keepMeans");
  o.keep_covariances = p.get_bool("keepCovariances");
  o.keep_weights = p.get_bool("keepWeights");
  o.keep_shapes = p.get_bool("keepShapes");
  o.keep_indices = p.get_bool("keepIndices");
  return std::make_unique<ElipsoidsFilter>(o);
}

}  // namespace robicp
