#include "robicp/filters/gestalt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "robicp/error.hpp"
#include "pca.hpp"

namespace robicp {

namespace {

using Cell = Eigen::Matrix<std::int64_t, 3, 1>;

// Cells of a given size over the bounding box of the cloud's finite points, numbered x first, then y, then z.
struct Grid {
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), size;
  Cell dims = Cell::Ones();

  Grid(const Matrix3Xf& pts, const Eigen::Vector3f& cell_size) : size(cell_size) {
    Eigen::Vector3f hi = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());
    lo = -hi;
    for (Index i = 0; i < pts.cols(); ++i)
      if (pts.col(i).allFinite()) lo = lo.cwiseMin(pts.col(i)), hi = hi.cwiseMax(pts.col(i));
    if (!(lo.array() <= hi.array()).all()) return;  // no finite point
    const Eigen::Array3d n = ((hi - lo).cast<double>().array() / size.cast<double>().array()).floor() + 1;
    if (n.prod() > 4e18) throw Error("GestaltDataPointsFilter: too many voxels; increase vSizeX/Y/Z or radius");
    dims = n.cast<std::int64_t>().matrix();
  }
  Cell cell(const Eigen::Vector3f& p) const {
    const Eigen::Array3d c = ((p - lo).cast<double>().array() / size.cast<double>().array()).floor();
    return c.max(0.0).min((dims.array() - 1).cast<double>()).cast<std::int64_t>().matrix();
  }
  std::uint64_t key(const Cell& c) const {
    return static_cast<std::uint64_t>(c[0] + dims[0] * (c[1] + dims[1] * c[2]));
  }

  // (key, point) of every finite point, sorted.
  std::vector<std::pair<std::uint64_t, int>> sorted(const Matrix3Xf& pts) const {
    std::vector<std::pair<std::uint64_t, int>> out;
    out.reserve(static_cast<size_t>(pts.cols()));
    for (Index i = 0; i < pts.cols(); ++i)
      if (pts.col(i).allFinite()) out.emplace_back(key(cell(pts.col(i))), static_cast<int>(i));
    std::sort(out.begin(), out.end());
    return out;
  }
};

// One random point of each occupied voxel, the voxel kept with probability ratio; ascending. libpointmatcher
// draws the keypoint from the whole cloud and writes its coordinates over the voxel's first point (its code
// notes the voxel's own points as the intent); here it is one of the voxel's points, and no point moves.
std::vector<int> keypoints(const Matrix3Xf& pts, const Eigen::Vector3f& voxel, double ratio, Rng& rng) {
  const auto cells = Grid(pts, voxel).sorted(pts);
  std::vector<int> out;
  for (size_t a = 0, b = 0; a < cells.size(); a = b) {
    while (b < cells.size() && cells[b].first == cells[a].first) ++b;
    if (rng.uniform() >= ratio) continue;
    out.push_back(
        cells[a + std::min(b - a - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(b - a)))].second);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The points within an axis-aligned box around a query: a grid of cells of the box's half side, so a box
// spans at most 3 cells along each axis, and each row of cells is one contiguous run of sorted keys.
class BoxSearch {
 public:
  BoxSearch(const Matrix3Xf& pts, float half_side)
      : pts_(pts), half_(half_side), grid_(pts, Eigen::Vector3f::Constant(half_side)), cells_(grid_.sorted(pts)) {}

  // Points p != q with |p - q| <= half_side along every axis.
  void find(const Eigen::Vector3f& q, std::vector<int>& out) const {
    out.clear();
    const Cell lo = grid_.cell((q.array() - half_).matrix()), hi = grid_.cell((q.array() + half_).matrix());
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        const auto first = std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(grid_.key({lo[0], y, z}), 0));
        const std::uint64_t last_key = grid_.key({hi[0], y, z});
        for (auto it = first; it != cells_.end() && it->first <= last_key; ++it) {
          const Eigen::Vector3f d = pts_.col(it->second) - q;
          if (d.cwiseAbs().maxCoeff() <= half_ && d != Eigen::Vector3f::Zero()) out.push_back(it->second);
        }
      }
  }

 private:
  const Matrix3Xf& pts_;
  float half_;
  Grid grid_;
  std::vector<std::pair<std::uint64_t, int>> cells_;
};

// Mean and variance of the heights in each of 4 rings x 8 sectors (ring after ring), Bosse & Zlot 2013.
struct GestaltBins {
  Eigen::Matrix<float, 32, 1> means = Eigen::Matrix<float, 32, 1>::Zero(), variances = means;
};

// `warped`: the neighbours' offsets in the keypoint's frame (x along the normal's horizontal part, z up).
GestaltBins gestalt_bins(const std::vector<Eigen::Vector3f>& warped, float radius) {
  GestaltBins g;
  Eigen::Matrix<float, 32, 1> count = Eigen::Matrix<float, 32, 1>::Zero();
  std::vector<int> bin(warped.size());
  for (size_t j = 0; j < warped.size(); ++j) {
    const Eigen::Vector3f& w = warped[j];
    double angle = std::atan2(w.x(), w.y());  // libpointmatcher's argument order: sectors from the y axis
    if (angle < 0) angle += 2 * M_PI;
    const int ring = std::min(3, static_cast<int>(std::floor(std::hypot(w.x(), w.y()) / (radius / 4))));
    const int sector = std::min(7, static_cast<int>(std::floor(angle / (M_PI / 4))));
    bin[j] = 8 * ring + sector;
    g.means[bin[j]] += w.z(), count[bin[j]] += 1;
  }
  for (int b = 0; b < 32; ++b)
    if (count[b] > 0) g.means[b] /= count[b];
  for (size_t j = 0; j < warped.size(); ++j) g.variances[bin[j]] += std::pow(warped[j].z() - g.means[bin[j]], 2.f);
  for (int b = 0; b < 32; ++b) {
    if (b >= 8 && g.means[b] == 0) {  // an empty outer bin repeats the one inside it
      g.means[b] = g.means[b - 8], g.variances[b] = g.variances[b - 8];
    } else if (count[b] > 0) {
      g.variances[b] /= count[b];
    }
  }
  return g;
}

// The descriptors of the kept keypoints, one column each, in keypoint order.
struct Outputs {
  Matrix3Xf normals, means, eig_values, warped;
  Eigen::MatrixXf eig_vectors, covariance, g_means, g_vars, shapes;
  Index n = 0;

  explicit Outputs(Index cap)
      : normals(3, cap),
        means(3, cap),
        eig_values(3, cap),
        warped(3, cap),
        eig_vectors(9, cap),
        covariance(9, cap),
        g_means(32, cap),
        g_vars(32, cap),
        shapes(2, cap) {}

  void store(const GestaltOptions& o, PointCloud& cloud) const {
    const auto put = [&](const char* name, const Eigen::MatrixXf& m) { cloud.set_descriptor(name, m.leftCols(n)); };
    if (o.keep_normals) cloud.normals = normals.leftCols(n);
    if (o.keep_means) put("means", means);
    if (o.keep_eigen_values) put("eigValues", eig_values);
    if (o.keep_eigen_vectors) put("eigVectors", eig_vectors);
    if (o.keep_covariances) put("covariance", covariance);
    if (!o.keep_gestalt_features) return;
    put("gestaltMeans", g_means), put("gestaltVariances", g_vars), put("warpedXYZ", warped);
    put("gestaltShapes", shapes);
  }
};

}  // namespace

// Describes keypoint q from its neighbours into column out.n (and counts it), or returns false to drop it.
static bool describe(const GestaltOptions& o, const Matrix3Xf& pts, const Eigen::Vector3f& q,
                     const std::vector<int>& nbrs, std::vector<Eigen::Vector3f>& warped, Outputs& out) {
  if (nbrs.empty()) return false;
  const Eigen::Vector3f origin = pts.col(nbrs[0]);
  Pca s = scatter_points([&](int j) { return pts.col(nbrs[static_cast<size_t>(j)]); }, static_cast<int>(nbrs.size()),
                         origin, true);
  const bool eigen =
      o.keep_normals || o.keep_eigen_values || o.keep_eigen_vectors || o.keep_covariances || o.keep_gestalt_features;
  if (eigen) decompose(s.cov, s);
  if (s.degenerate) return false;  // rank < 2: no plane to describe
  const Eigen::Vector3f mean = origin + s.mean_offset;
  const Index c = out.n;
  if (o.keep_gestalt_features) {
    const Eigen::Vector3f& l = s.values;  // ascending
    const float planarity = 2 * (l[1] - l[0]) / l.sum(), cylindricality = (l[2] - l[1]) / l.sum();
    const Eigen::Vector3f n = s.vectors.col(0);
    // libpointmatcher tests acos(n . up) < 10 deg, which depends on the sign the solver gives n; here |n . up|.
    if (planarity > 0.9f || std::abs(n.z()) > std::cos(10 * M_PI / 180)) return false;
    const Eigen::Vector3f x = Eigen::Vector3f(n.x(), n.y(), 0).normalized(), y(-x.y(), x.x(), 0);  // y = up x x
    warped.clear();
    for (const int j : nbrs) {
      const Eigen::Vector3f d = pts.col(j) - q;
      warped.emplace_back(x.dot(d), y.dot(d), d.z());
    }
    const GestaltBins g = gestalt_bins(warped, o.radius);
    out.g_means.col(c) = g.means, out.g_vars.col(c) = g.variances;
    out.shapes.col(c) << planarity, cylindricality;
    // libpointmatcher's warpedXYZ holds leftovers of other points; here it is the neighbours' mean in that frame.
    const Eigen::Vector3f m = mean - q;
    out.warped.col(c) << x.dot(m), y.dot(m), m.z();
  }
  out.normals.col(c) = s.vectors.col(0);
  out.means.col(c) = mean;
  out.eig_values.col(c) = s.values;
  out.eig_vectors.col(c) = flat(s.vectors);
  out.covariance.col(c) = flat(s.cov);
  ++out.n;
  return true;
}

void GestaltFilter::apply(PointCloud& cloud, Rng& rng) const {
  if (cloud.empty()) return;
  const std::vector<int> keys = keypoints(cloud.points, o_.voxel, o_.ratio, rng);
  const BoxSearch search(cloud.points, o_.radius);
  Outputs out(static_cast<Index>(keys.size()));
  std::vector<Index> kept;
  std::vector<int> nbrs;
  std::vector<Eigen::Vector3f> warped;
  for (const int k : keys) {
    const Eigen::Vector3f q = cloud.points.col(k);
    search.find(q, nbrs);
    if (describe(o_, cloud.points, q, nbrs, warped, out)) kept.push_back(k);
  }
  cloud.select(kept);
  out.store(o_, cloud);
}

ModuleSpec GestaltFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"GestaltDataPointsFilter",
          "Gestalt descriptors (Bosse & Zlot 2013) at random keypoints, one per voxel, kept with probability ratio",
          {double_param("ratio", 0.1, "probability of keeping a voxel's keypoint", 0.0000001, 0.9999999),
           double_param("radius", 5, "half side of the neighbourhood box (m): 4 rings x 8 sectors", 0.1, 2147483647),
           int_param("knn", 7, "unused (declared by libpointmatcher)", 3, 2147483647),
           double_param("vSizeX", 1.0, "voxel side along x (m)", 0, inf, true),
           double_param("vSizeY", 1.0, "voxel side along y (m)", 0, inf, true),
           double_param("vSizeZ", 1.0, "voxel side along z (m)", 0, inf, true),
           bool_param("keepMeans", false, "add 'means' (3): the neighbours' mean"),
           double_param("maxBoxDim", inf, "unused (declared by libpointmatcher)"),
           bool_param("averageExistingDescriptors", true, "unused (declared by libpointmatcher)"),
           double_param("maxTimeWindow", inf, "unused (declared by libpointmatcher)"),
           bool_param("keepNormals", true, "set the normals (smallest-eigenvalue eigenvector of the neighbours)"),
           bool_param("keepEigenValues", false, "add 'eigValues' (3, ascending, of the scatter)"),
           bool_param("keepEigenVectors", false, "add 'eigVectors' (9, column after column)"),
           bool_param("keepCovariances", false, "add 'covariance' (9): the neighbours' scatter, unnormalised"),
           bool_param("keepGestaltFeatures", true,
                      "add 'gestaltMeans', 'gestaltVariances' (32), 'warpedXYZ' (3), 'gestaltShapes' (2)")}};
}

std::unique_ptr<DataFilter> GestaltFilter::create(const Params& p) {
  GestaltOptions o;
  o.ratio = p.get_double("ratio");
  o.radius = static_cast<float>(p.get_double("radius"));
  o.knn = static_cast<int>(p.get_int("knn"));
  o.voxel = Eigen::Vector3d(p.get_double("vSizeX"), p.get_double("vSizeY"), p.get_double("vSizeZ")).cast<float>();
  o.keep_means = p.get_bool("keepMeans");
  o.max_box_dim = static_cast<float>(p.get_double("maxBoxDim"));
  o.average_existing_descriptors = p.get_bool("averageExistingDescriptors");
  o.max_time_window = p.get_double("maxTimeWindow");
  o.keep_normals = p.get_bool("keepNormals");
  o.keep_eigen_values = p.get_bool("keepEigenValues");
  o.keep_eigen_vectors = p.get_bool("keepEigenVectors");
  o.keep_covariances = p.get_bool("keepCovariances");
  o.keep_gestalt_features = p.get_bool("keepGestaltFeatures");
  return std::make_unique<GestaltFilter>(o);
}

}  // namespace robicp
