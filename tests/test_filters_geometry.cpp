// Geometric-descriptor data filters: Sphericality, Elipsoids, Gestalt, Saliency, SpectralDecomposition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "filters/box_split.hpp"
#include "robicp/error.hpp"
#include "robicp/filters/elipsoids.hpp"
#include "robicp/filters/gestalt.hpp"
#include "robicp/filters/saliency.hpp"
#include "robicp/filters/spectral_decomposition.hpp"
#include "robicp/filters/sphericality.hpp"
#include "robicp/filters/surface_normal.hpp"

using namespace robicp;

namespace {

void run(const DataFilter& f, PointCloud& c, std::uint64_t seed = 1) {
  Rng rng(seed);
  f.apply(c, rng);
  c.check_consistent();
}

Eigen::Vector3f random_in(Rng& rng, const Eigen::Vector3f& half) {
  return Eigen::Vector3f(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).cwiseProduct(half);
}

// n points uniform on a side x side square of the plane through `origin` with this normal.
PointCloud plane(int n, float side, const Eigen::Vector3f& normal, std::uint64_t seed = 3) {
  const Eigen::Vector3f u = normal.unitOrthogonal(), v = normal.cross(u).normalized();
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  for (int i = 0; i < n; ++i)
    c.points.col(i) =
        Eigen::Vector3f(10, -4, 2) + side / 2 * (float(rng.uniform(-1, 1)) * u + float(rng.uniform(-1, 1)) * v);
  return c;
}

PointCloud line(int n, float length, const Eigen::Vector3f& dir) {
  Rng rng(4);
  PointCloud c;
  c.points.resize(3, n);
  for (int i = 0; i < n; ++i) c.points.col(i) = float(rng.uniform(-length / 2, length / 2)) * dir.normalized();
  return c;
}

PointCloud blob(int n, float side) {
  Rng rng(5);
  PointCloud c;
  c.points.resize(3, n);
  for (int i = 0; i < n; ++i) c.points.col(i) = random_in(rng, Eigen::Vector3f::Constant(side / 2));
  return c;
}

double fraction_with_label(const PointCloud& c, float label) {
  const Eigen::MatrixXf& l = c.descriptor("labels");
  return static_cast<double>((l.array() == label).count()) / static_cast<double>(l.cols());
}

// Median of |a_i . axis| over the columns.
float median_alignment(const Matrix3Xf& a, const Eigen::Vector3f& axis) {
  std::vector<float> d(static_cast<size_t>(a.cols()));
  for (Index i = 0; i < a.cols(); ++i) d[static_cast<size_t>(i)] = std::abs(a.col(i).dot(axis.normalized()));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

Registry<DataFilter> registry() {
  Registry<DataFilter> r("data filter");
  register_data_filters(r);
  return r;
}

}  // namespace

// --- Sphericality ----------------------------------------------------------------------------------------------

TEST(Sphericality, ClosedFormFromEigenvaluesInAnyOrder) {
  // l = (1, 2, 4): unstructureness 1/4, structureness (2/4) (2 - 1) / sqrt(1 + 4).
  const SphericalityValues v = SphericalityFilter::of({4, 1, 2});
  EXPECT_FLOAT_EQ(v.unstructureness, 0.25f);
  EXPECT_FLOAT_EQ(v.structureness, 0.5f / std::sqrt(5.f));
  EXPECT_FLOAT_EQ(v.sphericality, 0.25f - 0.5f / std::sqrt(5.f));
  EXPECT_FLOAT_EQ(SphericalityFilter::of({0, 1, 1}).sphericality, -1);  // a plane
  EXPECT_FLOAT_EQ(SphericalityFilter::of({3, 3, 3}).sphericality, 1);   // uniform
  EXPECT_EQ(SphericalityFilter::of({0, 0, 2}).sphericality, 0);         // a line
  EXPECT_TRUE(std::isnan(SphericalityFilter::of({0, 0, 0}).sphericality));
  EXPECT_TRUE(std::isnan(SphericalityFilter::of({-1, 1, 2}).structureness));
}

TEST(Sphericality, WritesOneRowPerValueAsAsked) {
  PointCloud c;
  c.points = Matrix3Xf::Zero(3, 2);
  Eigen::MatrixXf eig(3, 2);
  eig << 0, 3, 1, 3, 1, 3;
  c.set_descriptor("eigValues", eig);
  run(SphericalityFilter(true, false), c);
  ASSERT_EQ(c.descriptor("sphericality").rows(), 1);
  EXPECT_FLOAT_EQ(c.descriptor("sphericality")(0, 0), -1);
  EXPECT_FLOAT_EQ(c.descriptor("sphericality")(0, 1), 1);
  EXPECT_FLOAT_EQ(c.descriptor("unstructureness")(0, 1), 1);
  EXPECT_FALSE(c.has("structureness"));
}

// On a plane the smallest eigenvalue is 0 (up to rounding): sphericality -l1 / l2, in [-1, 0); NaN where
// rounding made it negative.
TEST(Sphericality, PlaneAfterSurfaceNormalsIsMinusMiddleOverLargest) {
  PointCloud c = plane(400, 2, {1, 2, 3});
  SurfaceNormalOptions o;
  o.knn = 10;
  o.keep_eigen_values = true;
  run(SurfaceNormalFilter(o), c);
  run(SphericalityFilter(false, false), c);
  int finite = 0;
  for (Index i = 0; i < c.size(); ++i) {
    const Eigen::Vector3f l = c.descriptor("eigValues").col(i);
    const float s = c.descriptor("sphericality")(0, i);
    EXPECT_EQ(std::isnan(s), l[0] < 0) << i;
    if (std::isnan(s)) continue;
    ++finite;
    EXPECT_NEAR(s, -l[1] / l[2], 1e-3) << i;
  }
  EXPECT_GT(finite, 100);
}

TEST(Sphericality, MissingOrMisshapenEigenvaluesNameTheDescriptorAndItsMaker) {
  PointCloud c = plane(10, 1, {0, 0, 1});
  try {
    run(SphericalityFilter(false, false), c);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("SphericalityDataPointsFilter"), std::string::npos) << m;
    EXPECT_NE(m.find("'eigValues'"), std::string::npos) << m;
    EXPECT_NE(m.find("SurfaceNormalDataPointsFilter (keepEigenValues: 1)"), std::string::npos) << m;
  }
  c.set_descriptor("eigValues", Eigen::MatrixXf::Ones(2, c.size()));
  EXPECT_THROW(run(SphericalityFilter(false, false), c), Error);
}

// --- Box split and Elipsoids -----------------------------------------------------------------------------------

TEST(BoxSplit, BoxesHoldAtMostKnnPointsAndCoverTheCloudOnce) {
  const PointCloud c = blob(1000, 4);
  std::vector<BoxItem> items = box_items(c.points, false);
  std::vector<int> seen(1000, 0);
  int boxes = 0;
  split_boxes(items, 7, [&](int first, int last) {
    EXPECT_LE(last - first, 7);
    EXPECT_GE(last - first, 4);  // halves of a box above 7 points hold at least 4
    for (int j = first; j < last; ++j) ++seen[static_cast<size_t>(items[static_cast<size_t>(j)].id)];
    ++boxes;
  });
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
  EXPECT_EQ(boxes, 232);  // halving from 1000 (the left half takes the odd point) until at most 7 are left
}

TEST(Elipsoids, OnePointPerBoxOnThePlaneWithItsNormalAndDescriptors) {
  const Eigen::Vector3f n = Eigen::Vector3f(1, 2, 5).normalized();
  PointCloud c = plane(400, 4, n);
  Eigen::MatrixXf id(1, 400);
  for (int i = 0; i < 400; ++i) id(0, i) = float(i);
  c.set_descriptor("id", id);
  const Matrix3Xf input = c.points;
  ElipsoidsOptions o;
  o.sampling_method = 1;
  o.keep_eigen_values = o.keep_eigen_vectors = o.keep_covariances = o.keep_weights = o.keep_means = true;
  o.keep_shapes = o.keep_indices = o.keep_densities = true;
  run(ElipsoidsFilter(o), c);
  ASSERT_EQ(c.size(), 64);  // 400 -> 200 -> 100 -> 50 -> 25 -> 13 (7 + 6) and 12 (6 + 6): 4 boxes per 25
  EXPECT_EQ(c.descriptor("eigValues").rows(), 3);
  EXPECT_EQ(c.descriptor("eigVectors").rows(), 9);
  EXPECT_EQ(c.descriptor("covariance").rows(), 9);
  EXPECT_EQ(c.descriptor("shapes").rows(), 3);
  EXPECT_EQ(c.descriptor("pointIds").rows(), 7);
  EXPECT_EQ(c.descriptor("pointZ").rows(), 7);
  EXPECT_EQ(c.descriptor("densities").rows(), 1);
  EXPECT_FLOAT_EQ(c.descriptor("weights").sum(), 400);
  for (Index i = 0; i < c.size(); ++i) {
    EXPECT_NEAR(std::abs(c.normals.col(i).dot(n)), 1, 1e-4) << i;
    EXPECT_NEAR((c.points.col(i) - Eigen::Vector3f(10, -4, 2)).dot(n), 0, 1e-4) << "the mean lies on the plane";
    EXPECT_TRUE(c.points.col(i).isApprox(c.descriptor("means").col(i)));
    const Eigen::MatrixXf& ids = c.descriptor("pointIds");
    const int count = static_cast<int>(c.descriptor("numOfNN")(0, i));
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    float mean_id = 0;
    for (int j = 0; j < count; ++j) mean += input.col(static_cast<Index>(ids(j, i))), mean_id += ids(j, i) / count;
    EXPECT_TRUE((mean / count).isApprox(c.points.col(i), 1e-5f));
    EXPECT_NEAR(c.descriptor("id")(0, i), mean_id, 1e-3) << "the box's descriptors are averaged";
    for (int j = count; j < 7; ++j) EXPECT_EQ(ids(j, i), -1);
    const Eigen::Vector3f shapes = c.descriptor("shapes").col(i);
    EXPECT_NEAR(shapes.sum(), 1, 1e-5);  // P + C + S = l1 + l2 + l3 over their sum
    EXPECT_NEAR(shapes[2], 0, 1e-4);     // no sphericality on a plane
    const Eigen::Vector3f l = c.descriptor("eigValues").col(i);
    EXPECT_LE(l[0], l[1]);
    EXPECT_LE(l[1], l[2]);
    const Eigen::Map<const Eigen::Matrix3f> cov(c.descriptor("covariance").col(i).data());
    EXPECT_NEAR(cov.trace(), l.sum(), 1e-4 * l.sum());
  }
}

TEST(Elipsoids, RandomKeepsPointsInPlaceWithTheirBoxNormal) {
  const Eigen::Vector3f n = Eigen::Vector3f(0, 1, 1).normalized();
  PointCloud c = plane(2000, 4, n);
  const Matrix3Xf input = c.points;
  run(ElipsoidsFilter(), c);  // ratio 0.5, knn 7
  EXPECT_NEAR(c.size(), 1000, 100);
  EXPECT_GT(median_alignment(c.normals, n), 0.9999f);
  std::set<std::tuple<float, float, float>> in;
  for (Index i = 0; i < input.cols(); ++i) in.insert({input(0, i), input(1, i), input(2, i)});
  for (Index i = 0; i < c.size(); ++i) EXPECT_TRUE(in.count({c.points(0, i), c.points(1, i), c.points(2, i)}));
}

TEST(Elipsoids, DropsBoxesTooLargeCollinearOrNotPlanarEnough) {
  PointCloud c = plane(400, 4, {0, 0, 1});
  ElipsoidsOptions o;
  o.max_box_dim = 0.01f;
  run(ElipsoidsFilter(o), c);
  EXPECT_TRUE(c.empty());
  PointCloud l = line(200, 2, {1, 1, 0});
  run(ElipsoidsFilter(), l);
  EXPECT_TRUE(l.empty()) << "a box of collinear points has rank 1";
  o = ElipsoidsOptions();
  o.sampling_method = 1;
  o.min_planarity = 0.5f;
  PointCloud b = blob(400, 1);
  run(ElipsoidsFilter(o), b);
  PointCloud p = plane(400, 4, {0, 0, 1});
  run(ElipsoidsFilter(o), p);
  EXPECT_GT(p.size(), 2 * b.size()) << "boxes of a plane are planar, uniform ones seldom";
  EXPECT_GT(p.size(), 20);
}

// --- Gestalt ---------------------------------------------------------------------------------------------------

namespace {
// Lattice x in {-1, 0, 1}, y in {-3..3}, z in {0..4}: around the origin the scatter is diagonal with x the
// smallest axis (70 < 206 < 420), so the normal is +-x, planarity 0.39, and every column of the lattice holds
// heights 0..4 (mean 2, variance 2) except the keypoint's own, 1..4 (mean 2.5, variance 1.25).
PointCloud lattice() {
  PointCloud c;
  c.points.resize(3, 105);
  Index i = 0;
  for (int x = -1; x <= 1; ++x)
    for (int y = -3; y <= 3; ++y)
      for (int z = 0; z <= 4; ++z) c.points.col(i++) = Eigen::Vector3f(float(x), float(y), float(z));
  return c;
}
}  // namespace

TEST(Gestalt, HeightBinsAroundAKeypointInClosedForm) {
  PointCloud c = lattice();
  GestaltOptions o;
  o.ratio = 0.9999999;
  o.radius = 4;                               // rings 1 m wide, the box reaches the whole lattice from the origin
  o.voxel = Eigen::Vector3f::Constant(0.5f);  // one point per voxel: every point is a keypoint
  o.keep_means = o.keep_eigen_values = o.keep_eigen_vectors = o.keep_covariances = true;
  run(GestaltFilter(o), c);
  EXPECT_EQ(c.descriptor("gestaltMeans").rows(), 32);
  EXPECT_EQ(c.descriptor("gestaltVariances").rows(), 32);
  EXPECT_EQ(c.descriptor("warpedXYZ").rows(), 3);
  EXPECT_EQ(c.descriptor("gestaltShapes").rows(), 2);
  EXPECT_EQ(c.descriptor("covariance").rows(), 9);
  Index at = -1;
  for (Index i = 0; i < c.size(); ++i)
    if (c.points.col(i).isZero()) at = i;
  ASSERT_GE(at, 0) << "the origin is a kept keypoint";
  EXPECT_NEAR(std::abs(c.normals(0, at)), 1, 1e-6);
  const Eigen::VectorXf means = c.descriptor("gestaltMeans").col(at), vars = c.descriptor("gestaltVariances").col(at);
  EXPECT_FLOAT_EQ(means[0], 2.5f);
  EXPECT_FLOAT_EQ(vars[0], 1.25f);
  for (int b = 1; b < 8; ++b) EXPECT_EQ(means[b], 0) << "ring 0 holds only the keypoint's column";
  for (int ring = 1; ring < 4; ++ring) {
    int full = 0;
    for (int b = 8 * ring; b < 8 * ring + 8; ++b) {
      EXPECT_TRUE(means[b] == 0 || means[b] == 2 || means[b] == 2.5f) << b << ": " << means[b];
      EXPECT_FLOAT_EQ(vars[b], means[b] == 2 ? 2.f : means[b] == 2.5f ? 1.25f : 0.f) << b;
      full += means[b] == 2;
    }
    EXPECT_GE(full, 2) << "ring " << ring;
  }
  const float l0 = 70, l1 = 630 - 210.f * 210 / 104, l2 = 420;  // the scatter's eigenvalues, see lattice()
  EXPECT_NEAR(c.descriptor("gestaltShapes")(0, at), 2 * (l1 - l0) / (l0 + l1 + l2), 1e-5);
  EXPECT_NEAR(c.descriptor("gestaltShapes")(1, at), (l2 - l1) / (l0 + l1 + l2), 1e-5);
  EXPECT_NEAR(c.descriptor("eigValues")(0, at), l0, 1e-3);
  EXPECT_NEAR(c.descriptor("means")(2, at), 210.f / 104, 1e-5);
}

TEST(Gestalt, DropsPlanarAndHorizontalNeighbourhoods) {
  PointCloud wall = plane(2000, 4, {1, 0, 0});  // the box of any keypoint holds the whole square
  run(GestaltFilter(), wall);
  EXPECT_TRUE(wall.empty()) << "planarity above 0.9";
  PointCloud c = lattice();
  c.points.row(0).swap(c.points.row(2));  // x and z exchanged: the normal is vertical
  GestaltOptions o;
  o.ratio = 0.9999999;
  o.radius = 4;
  o.voxel = Eigen::Vector3f::Constant(0.5f);
  run(GestaltFilter(o), c);
  for (Index i = 0; i < c.size(); ++i) {
    EXPECT_LT(std::abs(c.normals(2, i)), std::cos(10 * M_PI / 180));
    EXPECT_FALSE(c.points.col(i).isZero()) << "the origin's normal is vertical";
  }
}

TEST(Gestalt, KeypointsAreInputPointsOnePerVoxelAtMost) {
  PointCloud c = blob(3000, 10);
  c.points.row(2) *= 0.5f;
  const Matrix3Xf input = c.points;
  GestaltOptions o;
  o.ratio = 0.5;
  run(GestaltFilter(o), c, 7);
  ASSERT_GT(c.size(), 10);
  std::set<std::tuple<int, int, int>> voxels;
  for (Index i = 0; i < c.size(); ++i) {
    bool found = false;
    for (Index j = 0; j < input.cols() && !found; ++j) found = input.col(j) == c.points.col(i);
    EXPECT_TRUE(found);
    const Eigen::Vector3f v = c.points.col(i) - input.rowwise().minCoeff();
    EXPECT_TRUE(voxels.insert({int(std::floor(v.x())), int(std::floor(v.y())), int(std::floor(v.z()))}).second);
  }
  PointCloud again = blob(3000, 10);
  again.points.row(2) *= 0.5f;
  run(GestaltFilter(o), again, 7);
  EXPECT_EQ(again.points, c.points) << "deterministic per seed";
}

// --- Tensor voting: Saliency and SpectralDecomposition ---------------------------------------------------------

TEST(Saliency, PlaneIsSurfaceWithItsNormal) {
  const Eigen::Vector3f n = Eigen::Vector3f(1, -2, 2).normalized();
  PointCloud c = plane(2000, 2, n);
  run(SaliencyFilter(), c);
  EXPECT_GT(fraction_with_label(c, 3), 0.95);
  EXPECT_GT(median_alignment(c.normals, n), 0.999f);
  EXPECT_EQ(c.descriptor("surfaceness").rows(), 1);
  EXPECT_EQ(c.descriptor("tangents").rows(), 3);
  EXPECT_EQ(c.descriptor("sticks").rows(), 4);
  EXPECT_EQ(c.descriptor("plates").rows(), 7);
  EXPECT_EQ(c.descriptor("balls").rows(), 1);
  EXPECT_EQ(c.descriptor("sticks").bottomRows(3), c.normals);
}

TEST(Saliency, LineIsCurveWithItsTangent) {
  const Eigen::Vector3f d = Eigen::Vector3f(3, 1, -1).normalized();
  PointCloud c = line(600, 2, d);
  run(SaliencyFilter(), c);
  EXPECT_GT(fraction_with_label(c, 2), 0.95);
  EXPECT_GT(median_alignment(c.descriptor("tangents"), d), 0.999f);
}

TEST(Saliency, UniformBlobIsPoint) {
  PointCloud c = blob(3000, 0.6f);
  run(SaliencyFilter(), c);
  EXPECT_GT(fraction_with_label(c, 1), 0.8);
}

TEST(Saliency, KeepsOnlyTheSaliencesWhenAsked) {
  PointCloud c = plane(300, 1, {0, 0, 1});
  SaliencyOptions o;
  o.keep_normals = o.keep_labels = o.keep_tensors = false;
  run(SaliencyFilter(o), c);
  EXPECT_TRUE(c.has("surfaceness") && c.has("curveness") && c.has("pointness"));
  EXPECT_FALSE(c.has_normals() || c.has("labels") || c.has("sticks") || c.has("tangents"));
}

TEST(SpectralDecomposition, ExpectedDecayMatchesQuadrature) {
  const double sigma = 0.2, r = 0.4;
  for (int dim = 1; dim <= 3; ++dim) {
    double num = 0, den = 0;  // radial weight x^(dim - 1) of a uniform segment, disc or ball
    for (int i = 0; i < 100000; ++i) {
      const double x = (i + 0.5) * r / 100000, w = std::pow(x, dim - 1);
      num += w * std::exp(-x * x / sigma), den += w;
    }
    EXPECT_NEAR(SpectralDecompositionFilter::expected_decay(dim, sigma, r), num / den, 1e-7) << dim;
  }
}

TEST(SpectralDecomposition, ThinsADensePlaneAndLabelsItSurface) {
  const Eigen::Vector3f n = Eigen::Vector3f(0, 1, 3).normalized();
  PointCloud c = plane(3000, 2, n);
  run(SpectralDecompositionFilter(), c);
  EXPECT_LT(c.size(), 2000) << "3000 points on 4 m^2 are denser than the uniform vote of radius 0.4";
  EXPECT_GT(c.size(), 100);
  EXPECT_GT(fraction_with_label(c, 3), 0.9);
  EXPECT_GT(median_alignment(c.normals, n), 0.99f);
  for (const char* d : {"lambda1", "lambda2", "lambda3", "balls", "surfaceness"}) EXPECT_EQ(c.descriptor(d).rows(), 1);
  EXPECT_EQ(c.descriptor("plates").rows(), 7);
  EXPECT_TRUE((c.descriptor("lambda1").array() >= c.descriptor("lambda2").array()).all());
  PointCloud again = plane(3000, 2, n);
  run(SpectralDecompositionFilter(), again);
  EXPECT_EQ(again.points, c.points) << "deterministic per seed";
}

TEST(SpectralDecomposition, LineIsCurveAndFewerPointsThanKLeaveTheCloud) {
  PointCloud c = line(1500, 2, {1, 0, 0});
  run(SpectralDecompositionFilter(), c);
  EXPECT_GT(fraction_with_label(c, 2), 0.9);
  PointCloud few = blob(30, 1);
  const Matrix3Xf before = few.points;
  run(SpectralDecompositionFilter(), few);  // k = 50 > 30 points
  EXPECT_EQ(few.points, before);
  EXPECT_TRUE(few.descriptors.empty());
}

TEST(Registry, GeometryFiltersWithLibpointmatcherDefaults) {
  const Registry<DataFilter> r = registry();
  for (const char* name : {"SphericalityDataPointsFilter", "ElipsoidsDataPointsFilter", "GestaltDataPointsFilter",
                           "SaliencyDataPointsFilter", "SpectralDecompositionDataPointsFilter"}) {
    auto f = r.create(name);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->name(), name);
    for (const auto& p : r.find(name)->params) EXPECT_FALSE(p.doc.empty()) << name << "." << p.name;
  }
  const auto def = [&](const char* m, const char* p) {
    for (const auto& s : r.find(m)->params)
      if (s.name == p) return std::stod(s.default_value);
    return std::nan("");
  };
  EXPECT_EQ(def("ElipsoidsDataPointsFilter", "knn"), 7);
  EXPECT_EQ(def("ElipsoidsDataPointsFilter", "ratio"), 0.5);
  EXPECT_EQ(def("GestaltDataPointsFilter", "ratio"), 0.1);
  EXPECT_EQ(def("GestaltDataPointsFilter", "radius"), 5);
  EXPECT_EQ(def("SaliencyDataPointsFilter", "k"), 50);
  EXPECT_EQ(def("SpectralDecompositionDataPointsFilter", "radius"), 0.4);
  EXPECT_EQ(def("SpectralDecompositionDataPointsFilter", "itMax"), 10);
  EXPECT_THROW(r.create("ElipsoidsDataPointsFilter", {{"samplingMethod", "2"}}), ConfigError);
  EXPECT_THROW(r.create("SaliencyDataPointsFilter", {{"k", "5"}}), ConfigError);
  EXPECT_THROW(r.create("GestaltDataPointsFilter", {{"vSizeX", "0"}}), ConfigError);
}
