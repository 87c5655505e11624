// Stage 1 data filters: each test checks a property the filter promises, with libpointmatcher's semantics.
#include <gtest/gtest.h>

#include <cstring>
#include <cmath>
#include <numeric>
#include <set>
#include <tuple>

#include "robicp/error.hpp"
#include "robicp/filters/crop.hpp"
#include "robicp/filters/max_density.hpp"
#include "robicp/filters/orientation.hpp"
#include "robicp/filters/random_sampling.hpp"
#include "robicp/filters/surface_normal.hpp"
#include "robicp/filters/voxel_grid.hpp"
#include "support/test_support.hpp"

using namespace robicp;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

PointCloud uniform_cube(int n, float side, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) c.points(a, i) = static_cast<float>(rng.uniform(-side / 2, side / 2));
  return c;
}

// Descriptors "id" (original index) and "copy" (the point itself), to check alignment after subsampling.
void tag(PointCloud& c) {
  Eigen::MatrixXf id(1, c.size());
  for (Index i = 0; i < c.size(); ++i) id(0, i) = static_cast<float>(i);
  c.set_descriptor("id", id);
  c.set_descriptor("copy", c.points);
}

std::vector<Index> ids_of(const PointCloud& c) {
  std::vector<Index> out;
  for (Index i = 0; i < c.size(); ++i) out.push_back(static_cast<Index>(c.descriptor("id")(0, i)));
  return out;
}

// Every column still carries its own point: the filter kept descriptors aligned (NaN-aware).
void expect_aligned(const PointCloud& c) {
  c.check_consistent();
  const Eigen::MatrixXf& copy = c.descriptor("copy");
  for (Index i = 0; i < c.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!std::isnan(c.points(a, i))) {
        ASSERT_EQ(copy(a, i), c.points(a, i)) << "column " << i;
      }
}

Registry<DataFilter> registry() {
  Registry<DataFilter> r("data filter");
  register_data_filters(r);
  return r;
}

void run(const DataFilter& f, PointCloud& c, std::uint64_t seed = 1) {
  Rng rng(seed);
  f.apply(c, rng);
}

SurfaceNormalOptions with_densities(int knn) {
  SurfaceNormalOptions o;
  o.knn = knn;
  o.keep_densities = true;
  return o;
}

}  // namespace

// --- SurfaceNormal -------------------------------------------------------------------------------------------

TEST(SurfaceNormal, PlaneNormalsAreThePlaneNormal) {
  const Eigen::Vector3f n = Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized();
  const Eigen::Vector3f u = n.unitOrthogonal(), v = n.cross(u);
  const Eigen::Vector3f origin(40, -25, 7);  // far from 0: float precision must hold
  Rng rng(3);
  PointCloud c;
  c.points.resize(3, 5000);
  for (Index i = 0; i < c.size(); ++i)
    c.points.col(i) = origin + u * float(rng.uniform(-5, 5)) + v * float(rng.uniform(-5, 5));
  SurfaceNormalOptions o;
  o.knn = 20;
  run(SurfaceNormalFilter(o), c);
  ASSERT_TRUE(c.has_normals());
  for (Index i = 0; i < c.size(); ++i) {
    ASSERT_NEAR(std::abs(c.normals.col(i).dot(n)), 1.0, 1e-3) << "point " << i;
    ASSERT_NEAR(c.normals.col(i).norm(), 1.0, 1e-5);
  }
}

TEST(SurfaceNormal, RoomFloorNormalsAreVerticalAwayFromEdges) {
  PointCloud c = test::make_room(25000, 5);
  SurfaceNormalOptions o;
  o.knn = 20;
  run(SurfaceNormalFilter(o), c);
  // Floor points whose 20 neighbours (radius ~0.3 m) cannot reach a wall, the box or the pillar.
  auto clear = [](const Eigen::Vector3f& p) {
    const bool walls = std::abs(p.x()) < 3.5f && std::abs(p.y()) < 2.5f;
    const bool box = p.x() > 0.5f && p.x() < 2.7f && p.y() > 0 && p.y() < 2;
    const bool pillar = p.x() > -2.5f && p.x() < -1.1f && p.y() > -2 && p.y() < -0.6f;
    return p.z() == 0 && walls && !box && !pillar;
  };
  int checked = 0;
  for (Index i = 0; i < c.size(); ++i)
    if (clear(c.points.col(i))) {
      ++checked;
      ASSERT_NEAR(std::abs(c.normals(2, i)), 1.0, 1e-3) << "point " << i;
    }
  EXPECT_GT(checked, 1000);
}

// Cubic lattice of spacing h: the 7, 19 and 27 nearest neighbours of an interior point are the centre plus
// whole shells, symmetric, so their mean is the point and the farthest is at h, sqrt(2) h and sqrt(3) h.
TEST(SurfaceNormal, GridDensityMatchesClosedForm) {
  const float h = 0.1f;
  const int m = 12;
  PointCloud c;
  c.points.resize(3, m * m * m);
  for (int i = 0, p = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) c.points.col(p++) = Eigen::Vector3f(i * h, j * h, k * h);
  const std::pair<int, double> shells[] = {{7, 1.0}, {19, std::sqrt(2.0)}, {27, std::sqrt(3.0)}};
  for (const auto& [knn, r] : shells) {
    PointCloud g = c;
    run(SurfaceNormalFilter(with_densities(knn)), g);
    const double expected = knn / (4.0 / 3.0 * M_PI * std::pow(r * h, 3));
    const Eigen::MatrixXf& d = g.descriptor("densities");
    for (int i = 2; i < m - 2; ++i)
      for (int j = 2; j < m - 2; ++j)
        for (int k = 2; k < m - 2; ++k) ASSERT_NEAR(d(0, (i * m + j) * m + k), expected, 1e-3 * expected) << knn;
  }
}

TEST(SurfaceNormal, OptionalDescriptorsHaveLibpointmatcherNamesAndShapes) {
  PointCloud c = test::make_room(2000, 1);
  SurfaceNormalOptions o;
  o.knn = 8;
  o.keep_densities = o.keep_eigen_values = o.keep_eigen_vectors = o.keep_matched_ids = o.keep_mean_dist = true;
  run(SurfaceNormalFilter(o), c);
  c.check_consistent();
  EXPECT_EQ(c.descriptor("densities").rows(), 1);
  EXPECT_EQ(c.descriptor("eigValues").rows(), 3);
  EXPECT_EQ(c.descriptor("eigVectors").rows(), 9);
  EXPECT_EQ(c.descriptor("matchedIds").rows(), 8);
  EXPECT_EQ(c.descriptor("meanDists").rows(), 1);
  const Eigen::MatrixXf& ev = c.descriptor("eigValues");
  for (Index i = 0; i < c.size(); ++i) {
    EXPECT_LE(ev(0, i), ev(1, i));
    EXPECT_LE(ev(1, i), ev(2, i));
    EXPECT_EQ(c.descriptor("matchedIds")(0, i), static_cast<float>(i));  // closest neighbour: the point itself
    // The normal is the first eigenvector.
    EXPECT_EQ(c.normals.col(i), c.descriptor("eigVectors").col(i).head<3>());
  }
}

TEST(SurfaceNormal, CollinearNeighbourhoodIsDegenerate) {
  PointCloud c;
  c.points.resize(3, 10);
  for (int i = 0; i < 10; ++i) c.points.col(i) = Eigen::Vector3f(0.1f * i, 0.2f * i, -0.05f * i);
  SurfaceNormalOptions o = with_densities(5);
  o.keep_mean_dist = true;
  run(SurfaceNormalFilter(o), c);
  for (Index i = 0; i < c.size(); ++i) {  // libpointmatcher: zero normal and density, meanDist max size_t
    EXPECT_EQ(c.normals.col(i), Eigen::Vector3f::Zero());
    EXPECT_EQ(c.descriptor("densities")(0, i), 0.f);
    EXPECT_GT(c.descriptor("meanDists")(0, i), 1e18f);
  }
}

TEST(SurfaceNormal, MaxDistLimitsNeighbours) {
  PointCloud c;  // two far clusters of 4 points: with maxDist, no neighbour crosses
  c.points.resize(3, 8);
  for (int i = 0; i < 8; ++i) c.points.col(i) = Eigen::Vector3f((i % 2) * 0.1f, ((i / 2) % 2) * 0.1f, i < 4 ? 0 : 10);
  SurfaceNormalOptions o;
  o.knn = 6;
  o.max_dist = 1;
  o.keep_matched_ids = true;
  run(SurfaceNormalFilter(o), c);
  const Eigen::MatrixXf& ids = c.descriptor("matchedIds");
  for (Index i = 0; i < 8; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_EQ(ids(j, i) < 4, i < 4);
    EXPECT_EQ(ids(4, i), -1.f);
    EXPECT_NEAR(std::abs(c.normals(2, i)), 1.0, 1e-5);
  }
}

TEST(SurfaceNormal, SmoothedNormalsStayUnitAndOnThePlane) {
  PointCloud c = uniform_cube(3000, 4, 2);
  c.points.row(2).setZero();
  SurfaceNormalOptions o;
  o.knn = 10;
  o.smooth_normals = true;
  run(SurfaceNormalFilter(o), c);
  for (Index i = 0; i < c.size(); ++i) ASSERT_NEAR(std::abs(c.normals(2, i)), 1.0, 1e-5);
}

// SurfaceNormal then MaxDensity, fused by apply_filters (normals only for the points kept), gives bit for bit what
// the two filters give in turn: on a room with a line of collinear points (rank 1: the fast rank test cannot
// certify them) and a NaN point (no neighbour), for the reference's options and the reading's (densities only).
TEST(SurfaceNormal, FusedWithMaxDensityEqualsTheTwoFiltersInTurn) {
  PointCloud room = test::make_room(25000, 7);
  const Index n0 = room.size();
  room.points.conservativeResize(3, n0 + 41);
  for (int i = 0; i < 40; ++i) room.points.col(n0 + i) = Eigen::Vector3f(1 + 0.01f * i, 0.5f + 0.02f * i, 1.5f);
  room.points.col(n0 + 40).setConstant(kNaN);
  auto same_bits = [](const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<size_t>(a.size())) == 0;
  };
  for (const bool normals : {true, false}) {
    SurfaceNormalOptions o = with_densities(20);
    o.keep_normals = normals;
    o.keep_eigen_values = o.keep_eigen_vectors = o.keep_mean_dist = o.keep_matched_ids = normals;
    PointCloud probe = room;
    run(SurfaceNormalFilter(o), probe);
    Eigen::ArrayXf d = probe.descriptor("densities").row(0).transpose().array();
    std::nth_element(d.data(), d.data() + d.size() / 2, d.data() + d.size());
    const DataFilterChain chain = {std::make_shared<SurfaceNormalFilter>(o),
                                   std::make_shared<MaxDensityFilter>(d[d.size() / 2])};  // drops ~ a quarter
    PointCloud fused = room, in_turn = room;
    Rng r1(5), r2(5);
    apply_filters(chain, fused, r1);
    for (const auto& f : chain) f->apply(in_turn, r2);
    ASSERT_LT(in_turn.size(), room.size() - 2000);
    EXPECT_TRUE(same_bits(fused.points, in_turn.points));
    EXPECT_TRUE(same_bits(fused.normals, in_turn.normals));
    for (const char* name : {"densities", "eigValues", "eigVectors", "meanDists", "matchedIds"}) {
      ASSERT_EQ(fused.has(name), in_turn.has(name)) << name;
      if (fused.has(name)) EXPECT_TRUE(same_bits(fused.descriptor(name), in_turn.descriptor(name))) << name;
    }
    EXPECT_EQ(r1.uniform(), r2.uniform());  // the same draws were made
  }
  // The shortcut is taken only where it is exact: not before another filter, not with smoothed normals.
  PointCloud c = room;
  Rng rng(1);
  SurfaceNormalOptions smooth = with_densities(20);
  smooth.smooth_normals = true;
  EXPECT_TRUE(SurfaceNormalFilter(with_densities(20)).apply_fused(MaxDensityFilter(10), c, rng));
  EXPECT_FALSE(SurfaceNormalFilter(with_densities(20)).apply_fused(RandomSamplingFilter(0.5), c, rng));
  EXPECT_FALSE(SurfaceNormalFilter(smooth).apply_fused(MaxDensityFilter(10), c, rng));
}

// --- MaxDensity ----------------------------------------------------------------------------------------------

TEST(MaxDensity, DenseRegionThinnedToTheCapSparseUntouched) {
  const int dense = 40000, sparse = 2000;
  const double cap = 10, rho = 100;
  PointCloud c = uniform_cube(dense + sparse, 1, 4);
  Eigen::MatrixXf d(1, c.size());
  d.leftCols(dense).setConstant(float(rho));
  d.rightCols(sparse).setConstant(5);
  c.set_descriptor("densities", d);
  tag(c);
  run(MaxDensityFilter(cap), c, 9);
  expect_aligned(c);
  const std::vector<Index> kept = ids_of(c);
  const auto n_dense = std::count_if(kept.begin(), kept.end(), [&](Index i) { return i < dense; });
  EXPECT_EQ(static_cast<Index>(kept.size()) - n_dense, sparse);  // every sparse point kept
  // Density left = rho * kept fraction, expected to be the cap; binomial sd of the count is 60.
  EXPECT_NEAR(rho * double(n_dense) / dense, cap, 4 * rho * std::sqrt(dense * 0.1 * 0.9) / dense);
  EXPECT_EQ(c.descriptor("densities")(0, 0), float(rho));  // libpointmatcher does not rewrite densities
}

TEST(MaxDensity, MeasuredDensityOfAUniformCloudFallsToTheCap) {
  PointCloud c = uniform_cube(60000, 1, 6);  // 60000 points per m^3
  run(SurfaceNormalFilter(with_densities(20)), c);
  const float cap = 6000;
  run(MaxDensityFilter(cap), c, 3);
  // Points per m^3 actually left, inside the cube (away from its faces, where estimates are biased low).
  const Eigen::Vector3d lo(-0.4, -0.4, -0.4), hi(0.4, 0.4, 0.4);
  PointCloud inner = c;
  run(BoundingBoxFilter(lo, hi, false), inner);
  const double left = inner.size() / std::pow(0.8, 3);
  EXPECT_NEAR(left, cap, 0.2 * cap);  // the kNN estimator is noisy and not unbiased: 20 %
}

TEST(MaxDensity, MissingDensitiesIsAClearError) {
  PointCloud c = uniform_cube(10, 1, 1);
  try {
    run(MaxDensityFilter(10), c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("densities"), std::string::npos) << e.what();
  }
}

// --- RandomSampling ------------------------------------------------------------------------------------------

TEST(RandomSampling, KeepsAboutPNAndIsSeeded) {
  const int n = 100000;
  const double p = 0.75;
  PointCloud base = uniform_cube(n, 1, 1);
  tag(base);
  PointCloud a = base, b = base, other = base;
  run(RandomSamplingFilter(p), a, 11);
  run(RandomSamplingFilter(p), b, 11);
  run(RandomSamplingFilter(p), other, 12);
  EXPECT_NEAR(double(a.size()), p * n, 4 * std::sqrt(n * p * (1 - p)));
  EXPECT_EQ(ids_of(a), ids_of(b));
  EXPECT_NE(ids_of(a), ids_of(other));
  expect_aligned(a);
  const std::vector<Index> kept = ids_of(a);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
}

TEST(RandomSampling, ExactCountMethodKeepsRoundPN) {
  PointCloud base = uniform_cube(1001, 1, 1);
  tag(base);
  PointCloud a = base, b = base, other = base;
  run(RandomSamplingFilter(0.3, SamplingMethod::ExactCount), a, 5);
  run(RandomSamplingFilter(0.3, SamplingMethod::ExactCount), b, 5);
  run(RandomSamplingFilter(0.3, SamplingMethod::ExactCount), other, 6);
  EXPECT_EQ(a.size(), 300);
  EXPECT_EQ(ids_of(a), ids_of(b));
  EXPECT_NE(ids_of(a), ids_of(other));
  expect_aligned(a);
}

TEST(RandomSampling, ProbabilityZeroAndOne) {
  PointCloud a = uniform_cube(500, 1, 1), b = a;
  run(RandomSamplingFilter(0), a);
  run(RandomSamplingFilter(1), b);
  EXPECT_EQ(a.size(), 0);
  EXPECT_EQ(b.size(), 500);
}

// --- VoxelGrid -----------------------------------------------------------------------------------------------

// Points jittered inside distinct cells of a grid anchored at the cloud's minimum corner (point 0 at the origin).
PointCloud one_per_voxel(double size, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, 300);
  c.normals.resize(3, 300);
  c.points.col(0).setZero();  // the minimum corner: cells start at 0
  for (Index i = 1; i < c.size(); ++i) {
    const Index cell[3] = {i % 10, (i / 10) % 10, i / 100};  // 10 x 10 x 3 distinct cells
    for (int a = 0; a < 3; ++a) c.points(a, i) = float((double(cell[a]) + rng.uniform(0.05, 0.9)) * size);
  }
  for (Index i = 0; i < c.size(); ++i) c.normals.col(i) = Eigen::Vector3f(float(rng.normal()), 1, 0).normalized();
  tag(c);
  return c;
}

TEST(VoxelGrid, OnePointPerVoxelIsUnchanged) {
  const PointCloud c = one_per_voxel(0.5, 1);
  for (const bool avg : {true, false}) {
    PointCloud v = c;
    VoxelGridOptions o;
    o.size = {0.5, 0.5, 0.5};
    o.average_existing_descriptors = avg;
    run(VoxelGridFilter(o), v);
    std::set<std::array<int, 3>> cells;
    for (Index i = 0; i < c.size(); ++i)
      cells.insert({int(c.points(0, i) / 0.5f), int(c.points(1, i) / 0.5f), int(c.points(2, i) / 0.5f)});
    ASSERT_EQ(static_cast<size_t>(c.size()), cells.size()) << "test cloud must have one point per cell";
    EXPECT_EQ(v.points, c.points);
    EXPECT_EQ(v.normals, c.normals);
    EXPECT_EQ(v.descriptors, c.descriptors);
  }
}

TEST(VoxelGrid, PointsInOneVoxelMergeToTheirCentroid) {
  PointCloud c;
  c.points.resize(3, 5);
  c.points << 0.1f, 0.5f, 5.2f, 0.3f, 0.9f,  //
      0.1f, 0.2f, 5.1f, 0.6f, 0.3f,          //
      0.0f, 0.4f, 5.3f, 0.8f, 0.1f;
  c.normals.resize(3, 5);
  c.normals << 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 0, 0, 1, 0;
  tag(c);
  VoxelGridOptions o;
  run(VoxelGridFilter(o), c);
  ASSERT_EQ(c.size(), 2);
  // Points 0, 1, 3, 4 share voxel (0,0,0) from the minimum corner (0.1, 0.1, 0); point 2 is alone.
  EXPECT_TRUE(c.points.col(0).isApprox(Eigen::Vector3f(0.45f, 0.3f, 0.325f), 1e-6f));
  EXPECT_EQ(c.points.col(1), Eigen::Vector3f(5.2f, 5.1f, 5.3f));
  EXPECT_FLOAT_EQ(c.descriptor("id")(0, 0), (0 + 1 + 3 + 4) / 4.f);
  EXPECT_TRUE(c.normals.col(0).isApprox(Eigen::Vector3f(2, 1, 1).normalized(), 1e-6f));  // mean, re-normalised
  expect_aligned(c);  // "copy" is averaged like the points
}

TEST(VoxelGrid, CentreAndFirstPointOptions) {
  PointCloud c;
  c.points.resize(3, 3);
  c.points << 0, 0.2f, 0.7f, 0, 0.3f, 0.1f, 0, 0.9f, 0.4f;
  tag(c);
  VoxelGridOptions o;
  o.size = {0.5, 1, 1};
  o.use_centroid = false;
  o.average_existing_descriptors = false;
  run(VoxelGridFilter(o), c);
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.col(0), Eigen::Vector3f(0.25f, 0.5f, 0.5f));
  EXPECT_EQ(c.points.col(1), Eigen::Vector3f(0.75f, 0.5f, 0.5f));
  EXPECT_EQ(ids_of(c), (std::vector<Index>{0, 2}));
}

TEST(VoxelGrid, DeterministicAndRejectsNaN) {
  PointCloud a = test::make_room(20000, 2), b = a;
  VoxelGridOptions o;
  o.size = {0.2, 0.2, 0.2};
  run(VoxelGridFilter(o), a);
  run(VoxelGridFilter(o), b);
  EXPECT_LT(a.size(), 20000);
  EXPECT_EQ(a.points, b.points);
  b.points(1, 7) = kNaN;
  EXPECT_THROW(run(VoxelGridFilter(o), b), Error);
}

// --- MaxDist, MinDist, BoundingBox, RemoveNaN ----------------------------------------------------------------

// Runs `f` on a tagged random cloud and checks it kept exactly the points satisfying `keep`.
template <class Pred>
void expect_keeps(const DataFilter& f, Pred keep) {
  PointCloud c = uniform_cube(5000, 6, 8);
  tag(c);
  const PointCloud before = c;
  run(f, c);
  std::vector<Index> expected;
  for (Index i = 0; i < before.size(); ++i)
    if (keep(Eigen::Vector3d(before.points.col(i).cast<double>()))) expected.push_back(i);
  ASSERT_GT(expected.size(), 0u);
  ASSERT_LT(expected.size(), 5000u);
  EXPECT_EQ(ids_of(c), expected);
  expect_aligned(c);
}

TEST(Crop, MaxDistRadialAndAxis) {
  expect_keeps(MaxDistFilter(-1, 2), [](const Eigen::Vector3d& p) { return p.norm() < 2; });
  expect_keeps(MaxDistFilter(-1, -2), [](const Eigen::Vector3d& p) { return p.norm() < 2; });  // |maxDist|
  expect_keeps(MaxDistFilter(1, -0.5), [](const Eigen::Vector3d& p) { return p.y() < -0.5; });
}

TEST(Crop, MinDistRadialAndAxis) {
  expect_keeps(MinDistFilter(-1, 2), [](const Eigen::Vector3d& p) { return p.norm() > 2; });
  expect_keeps(MinDistFilter(2, 1), [](const Eigen::Vector3d& p) { return p.z() > 1; });
}

TEST(Crop, BoundingBoxInsideAndOutside) {
  const Eigen::Vector3d lo(-1, -2, 0), hi(1, 0.5, 2.5);
  auto inside = [&](const Eigen::Vector3d& p) { return (p.array() > lo.array()).all() && (p.array() < hi.array()).all(); };
  expect_keeps(BoundingBoxFilter(lo, hi, true), [&](const Eigen::Vector3d& p) { return !inside(p); });
  expect_keeps(BoundingBoxFilter(lo, hi, false), inside);
}

TEST(Crop, RemoveNaNRemovesExactlyTheNonFinitePoints) {
  PointCloud c = test::make_room(1000, 3);
  c.points(0, 3) = kNaN;
  c.points(2, 10) = kInf;
  c.points(1, 500) = -kInf;
  c.normals(1, 77) = kNaN;  // a NaN normal is no use either
  tag(c);
  run(RemoveNaNFilter(), c);
  std::vector<Index> expected(1000);
  std::iota(expected.begin(), expected.end(), 0);
  for (Index bad : {500, 77, 10, 3}) expected.erase(expected.begin() + bad);
  EXPECT_EQ(ids_of(c), expected);
  EXPECT_EQ(c.count_non_finite(), 0);
  expect_aligned(c);
}

// --- ObservationDirection, OrientNormals ---------------------------------------------------------------------

TEST(Orientation, NormalsFaceTheSensor) {
  PointCloud c = test::make_room(5000, 4);
  SurfaceNormalOptions o;
  o.knn = 10;
  run(SurfaceNormalFilter(o), c);  // PCA signs are arbitrary
  const Eigen::Vector3f sensor(0.5f, -0.3f, 1.2f);
  run(ObservationDirectionFilter(sensor), c);
  const Eigen::MatrixXf& dirs = c.descriptor("observationDirections");
  for (Index i = 0; i < c.size(); ++i) ASSERT_TRUE(dirs.col(i).isApprox(sensor - c.points.col(i)));
  PointCloud away = c;
  run(OrientNormalsFilter(true), c);
  run(OrientNormalsFilter(false), away);
  for (Index i = 0; i < c.size(); ++i) {
    ASSERT_GE(c.normals.col(i).dot(sensor - c.points.col(i)), 0.f);
    ASSERT_LE(away.normals.col(i).dot(sensor - c.points.col(i)), 0.f);
  }
}

TEST(Orientation, OrientNormalsNamesWhatIsMissing) {
  PointCloud c = uniform_cube(20, 1, 1);
  auto message = [](const DataFilter& f, PointCloud cloud) -> std::string {
    try {
      run(f, cloud);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(OrientNormalsFilter(), c).find("normals"), std::string::npos);
  run(SurfaceNormalFilter(), c);
  EXPECT_NE(message(OrientNormalsFilter(), c).find("observationDirections"), std::string::npos);
}

// --- Every filter -------------------------------------------------------------------------------------------

TEST(AllFilters, EmptyCloudPassesThrough) {
  PointCloud c;
  c.points.resize(3, 0);
  SurfaceNormalOptions o = with_densities(20);
  o.keep_eigen_values = o.keep_eigen_vectors = o.keep_matched_ids = o.keep_mean_dist = o.smooth_normals = true;
  run(SurfaceNormalFilter(o), c);
  run(MaxDensityFilter(10), c);
  run(RandomSamplingFilter(0.5), c);
  run(RandomSamplingFilter(0.5, SamplingMethod::ExactCount), c);
  run(VoxelGridFilter(), c);
  run(MaxDistFilter(), c);
  run(MinDistFilter(), c);
  run(BoundingBoxFilter(), c);
  run(RemoveNaNFilter(), c);
  run(ObservationDirectionFilter(), c);
  run(OrientNormalsFilter(), c);
  EXPECT_TRUE(c.empty());
  c.check_consistent();
}

// --- Registry ------------------------------------------------------------------------------------------------

TEST(Registry, AllLibpointmatcherModulesWithDefaults) {
  const Registry<DataFilter> r = registry();
  for (const char* name :
       {"SurfaceNormalDataPointsFilter", "MaxDensityDataPointsFilter", "RandomSamplingDataPointsFilter",
        "VoxelGridDataPointsFilter", "MaxDistDataPointsFilter", "MinDistDataPointsFilter",
        "BoundingBoxDataPointsFilter", "RemoveNaNDataPointsFilter", "ObservationDirectionDataPointsFilter",
        "OrientNormalsDataPointsFilter", "IdentityDataPointsFilter"}) {
    auto f = r.create(name);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->name(), name);
    EXPECT_FALSE(r.find(name)->doc.empty());
    for (const auto& p : r.find(name)->params) EXPECT_FALSE(p.doc.empty()) << name << "." << p.name;
  }
  EXPECT_EQ(r.find("SurfaceNormalDataPointsFilter")->params.front().default_value, "5");
  EXPECT_EQ(r.find("MaxDensityDataPointsFilter")->params.front().default_value, "10");
  EXPECT_EQ(r.find("RandomSamplingDataPointsFilter")->params.front().default_value, "0.75");
}

TEST(Registry, BadParametersAreConfigErrorsNamingThem) {
  const Registry<DataFilter> r = registry();
  const std::vector<std::tuple<std::string, std::string, std::string>> bad = {
      {"SurfaceNormalDataPointsFilter", "knnn", "5"},     {"SurfaceNormalDataPointsFilter", "knn", "0"},
      {"SurfaceNormalDataPointsFilter", "knn", "2.5"},    {"SurfaceNormalDataPointsFilter", "maxDist", "-1"},
      {"MaxDensityDataPointsFilter", "maxDensity", "0"},  {"RandomSamplingDataPointsFilter", "prob", "1.5"},
      {"RandomSamplingDataPointsFilter", "randomSamplingMethod", "2"},
      {"VoxelGridDataPointsFilter", "vSizeY", "0"},       {"MaxDistDataPointsFilter", "dim", "3"},
      {"OrientNormalsDataPointsFilter", "towardCenter", "maybe"}};
  for (const auto& [module, param, value] : bad) {
    try {
      r.create(module, {{param, value}});
      ADD_FAILURE() << module << " accepted " << param << " = " << value;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(param), std::string::npos) << e.what();
    }
  }
}

// The paper's chain (Table II) from libpointmatcher parameter strings, on both clouds' sizes.
TEST(Registry, PaperChainRuns) {
  const Registry<DataFilter> r = registry();
  std::vector<std::unique_ptr<DataFilter>> chain;
  chain.push_back(r.create("SurfaceNormalDataPointsFilter", {{"knn", "20"}, {"keepDensities", "1"}}));
  chain.push_back(r.create("MaxDensityDataPointsFilter", {{"maxDensity", "10000"}}));
  chain.push_back(r.create("RandomSamplingDataPointsFilter", {{"prob", "0.75"}}));
  PointCloud c = test::make_room(25000, 7), d = c;
  tag(c);
  tag(d);
  Rng r1(42), r2(42);
  for (const auto& f : chain) f->apply(c, r1);
  for (const auto& f : chain) f->apply(d, r2);
  expect_aligned(c);
  EXPECT_TRUE(c.has_normals());
  EXPECT_EQ(ids_of(c), ids_of(d));  // same seed, same result
  EXPECT_GT(c.size(), 1000);
  EXPECT_LT(c.size(), 0.75 * 25000 + 400);
}
