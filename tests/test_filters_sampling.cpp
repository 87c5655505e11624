// The sampling and descriptor data filters after libpointmatcher's: OctreeGrid, NormalSpace, CovarianceSampling,
// IncidenceAngle, CutAtDescriptorThreshold, AddDescriptor, RemoveSensorBias, AngleLimit. Each test checks the
// points kept against a hand computation, or descriptor values against their closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "robicp/error.hpp"
#include "robicp/filters/add_descriptor.hpp"
#include "robicp/filters/angle_limit.hpp"
#include "robicp/filters/covariance_sampling.hpp"
#include "robicp/filters/cut_at_descriptor_threshold.hpp"
#include "robicp/filters/incidence_angle.hpp"
#include "robicp/filters/normal_space.hpp"
#include "robicp/filters/octree_grid.hpp"
#include "robicp/filters/remove_sensor_bias.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/icp.hpp"
#include "support/test_support.hpp"

using namespace robicp;

namespace {

using test::cloud_of;
using test::ids_of;

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const double kPi = 3.14159265358979323846;

PointCloud run(const DataFilter& f, PointCloud c, std::uint64_t seed = 1) {
  Rng rng(seed);
  f.apply(c, rng);
  c.check_consistent();
  return c;
}

std::string error_of(const DataFilter& f, PointCloud c) {
  try {
    run(f, std::move(c));
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Points on the x axis at 0, 1, 2, 3, 7, 8. The root cube has centre x = 4 and half-side 4; with at most two
// points per node its leaves, depth first, are {0, 1}, {2}, {3}, {7, 8} (children by x above their centre:
// 4, then 2, then 1).
PointCloud axis_points() { return cloud_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {7, 0, 0}, {8, 0, 0}}); }

OctreeGridFilter octree(size_t max_points, double max_size, OctreeSampling s) {
  OctreeGridOptions o;
  o.max_points = max_points;
  o.max_size = max_size;
  o.sampling = s;
  return OctreeGridFilter(o);
}

}  // namespace

// --- OctreeGrid ----------------------------------------------------------------------------------------------

TEST(OctreeGrid, OnePointPerLeafKeepsAllInDepthFirstCellOrder) {
  // Cube corners given in scrambled order: each is alone in the child numbered x + 2 y + 4 z.
  PointCloud c = cloud_of({{1, 1, 1}, {0, 0, 0}, {1, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}});
  const PointCloud out = run(octree(1, 0, OctreeSampling::First), c);
  EXPECT_EQ(ids_of(out), (std::vector<int>{1, 4, 3, 6, 5, 2, 7, 0}));
}

TEST(OctreeGrid, MaxPointsLeavesByHand) {
  const PointCloud first = run(octree(2, 0, OctreeSampling::First), axis_points());
  EXPECT_EQ(ids_of(first), (std::vector<int>{0, 2, 3, 4}));
  const PointCloud centroid = run(octree(2, 0, OctreeSampling::Centroid), axis_points());
  ASSERT_EQ(centroid.size(), 4);
  const float x[] = {0.5f, 2, 3, 7.5f}, id[] = {0.5f, 2, 3, 4.5f};
  for (Index l = 0; l < 4; ++l) {
    EXPECT_FLOAT_EQ(centroid.points(0, l), x[l]);
    EXPECT_FLOAT_EQ(centroid.descriptor("id")(0, l), id[l]);  // descriptors averaged with the points
  }
  // Medoid of {0, 1}: both at 0.5 from the mean, the first wins; of {7, 8}: 7.
  EXPECT_EQ(ids_of(run(octree(2, 0, OctreeSampling::Medoid), axis_points())), (std::vector<int>{0, 2, 3, 4}));
}

TEST(OctreeGrid, MaxSizeStopsSplitting) {
  // Root side 8 > 4 splits once; both children have side 4: leaves {0, 1, 2, 3} and {7, 8}.
  const PointCloud out = run(octree(1, 4, OctreeSampling::Centroid), axis_points());
  ASSERT_EQ(out.size(), 2);
  EXPECT_FLOAT_EQ(out.points(0, 0), 1.5f);
  EXPECT_FLOAT_EQ(out.points(0, 1), 7.5f);
  // The medoid is a cloud point: of {0, 1, 2, 3} (mean 1.5) the first nearest, 1.
  EXPECT_EQ(ids_of(run(octree(1, 4, OctreeSampling::Medoid), axis_points())), (std::vector<int>{1, 4}));
}

TEST(OctreeGrid, CentroidNormalsAreUnitMeans) {
  PointCloud c = cloud_of({{0, 0, 0}, {0.1f, 0, 0}, {5, 0, 0}});
  c.normals.resize(3, 3);
  c.normals << 1, 0, 0, 0, 1, 0, 0, 0, 1;  // columns (1,0,0), (0,1,0), (0,0,1)
  const PointCloud out = run(octree(1, 4, OctreeSampling::Centroid), c);
  ASSERT_EQ(out.size(), 2);
  const float h = std::sqrt(0.5f);
  EXPECT_NEAR(out.normals(0, 0), h, 1e-6f);
  EXPECT_NEAR(out.normals(1, 0), h, 1e-6f);
  EXPECT_EQ(out.normals.col(1), Eigen::Vector3f(0, 0, 1));
}

TEST(OctreeGrid, RandomPicksEveryMemberOfALeafAndIsSeeded) {
  std::set<int> seen;
  for (std::uint64_t seed = 0; seed < 64; ++seed) {
    const PointCloud out = run(octree(1, 4, OctreeSampling::Random), axis_points(), seed);
    ASSERT_EQ(out.size(), 2);
    const std::vector<int> ids = ids_of(out);
    EXPECT_LE(ids[0], 3);
    EXPECT_GE(ids[1], 4);
    seen.insert(ids.begin(), ids.end());
    EXPECT_EQ(ids, ids_of(run(octree(1, 4, OctreeSampling::Random), axis_points(), seed)));
  }
  EXPECT_EQ(seen.size(), 6u);  // the last point of a leaf too
}

TEST(OctreeGrid, CoincidentPointsEndInOneLeaf) {
  const PointCloud c = cloud_of({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {4, 2, 3}});
  EXPECT_EQ(ids_of(run(octree(1, 0, OctreeSampling::First), c)), (std::vector<int>{0, 4}));
}

TEST(OctreeGrid, NaNPointsDoNotMoveTheCells) {
  // The cells are those of the finite points. Point 2 with y NaN is never above a centre in y: in the node of
  // {0, 1, 2, 3} (centre y = -2) it takes child 4, before {0, 1} (child 6) and {3} (child 7).
  PointCloud c = axis_points();
  c.points(1, 2) = kNaN;
  EXPECT_EQ(ids_of(run(octree(2, 0, OctreeSampling::First), c)), (std::vector<int>{2, 0, 3, 4}));
}

TEST(OctreeGrid, RegistryParameters) {
  const auto& r = registries().data_filters;
  EXPECT_NO_THROW(r.create("OctreeGridDataPointsFilter", {{"maxPointByNode", "5"}, {"samplingMethod", "3"}}));
  EXPECT_THROW(r.create("OctreeGridDataPointsFilter", {{"samplingMethod", "4"}}), ConfigError);
  EXPECT_THROW(r.create("OctreeGridDataPointsFilter", {{"maxPointByNode", "0"}}), ConfigError);
  EXPECT_THROW(r.create("OctreeGridDataPointsFilter", {{"maxSizeByNode", "-1"}}), ConfigError);
}

// --- NormalSpace ---------------------------------------------------------------------------------------------

namespace {
// `a` points with normal +z then `b` with normal `other`, on a line.
PointCloud two_normals(int a, int b, const Eigen::Vector3f& other) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < a + b; ++i) pts.emplace_back(static_cast<float>(i), 0, 0);
  PointCloud c = cloud_of(pts);
  c.normals.resize(3, a + b);
  for (int i = 0; i < a + b; ++i) c.normals.col(i) = i < a ? Eigen::Vector3f(0, 0, 1) : other;
  return c;
}
int count_at_least(const std::vector<int>& ids, int first) {
  int n = 0;
  for (int id : ids) n += id >= first;
  return n;
}
}  // namespace

TEST(NormalSpace, DrawsEvenlyFromTheNormalBuckets) {
  // 1900 points face +z, 100 face +x: two buckets, each chosen with probability 1/2 per draw.
  const PointCloud out = run(NormalSpaceFilter(100), two_normals(1900, 100, {1, 0, 0}), 7);
  ASSERT_EQ(out.size(), 100);
  const std::vector<int> ids = ids_of(out);
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  EXPECT_EQ(std::set<int>(ids.begin(), ids.end()).size(), 100u);
  const int x_facing = count_at_least(ids, 1900);
  EXPECT_GT(x_facing, 30);  // Binomial(100, 1/2): 50 +- 5 (random sampling would keep about 5)
  EXPECT_LT(x_facing, 70);
}

TEST(NormalSpace, OppositePolesAreDifferentBuckets) {
  // 2 points face -z among 98 facing +z. In a bucket of their own they are drawn at 1/2 per draw: 1.625 of
  // them on average in 4 draws (libpointmatcher's wrap of theta = pi into the +z bucket gives 0.08).
  int kept = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed)
    kept += count_at_least(ids_of(run(NormalSpaceFilter(4), two_normals(98, 2, {0, 0, -1}), seed)), 98);
  EXPECT_GT(kept / 200.0, 1.4);
  EXPECT_LT(kept / 200.0, 1.85);
}

TEST(NormalSpace, SeededByChainAndParameter) {
  const PointCloud c = two_normals(500, 500, {0, 1, 0});
  EXPECT_EQ(ids_of(run(NormalSpaceFilter(50, 1), c, 3)), ids_of(run(NormalSpaceFilter(50, 1), c, 3)));
  EXPECT_NE(ids_of(run(NormalSpaceFilter(50, 1), c, 3)), ids_of(run(NormalSpaceFilter(50, 2), c, 3)));
  EXPECT_NE(ids_of(run(NormalSpaceFilter(50, 1), c, 3)), ids_of(run(NormalSpaceFilter(50, 1), c, 4)));
  EXPECT_EQ(run(NormalSpaceFilter(1000), c).size(), 1000);  // nbSample >= N: unchanged
}

TEST(NormalSpace, MissingNormalsNamesThem) {
  const std::string e = error_of(NormalSpaceFilter(2), axis_points());
  EXPECT_TRUE(contains(e, "NormalSpaceDataPointsFilter") && contains(e, "normals") &&
              contains(e, "SurfaceNormalDataPointsFilter"))
      << e;
}

// --- CovarianceSampling --------------------------------------------------------------------------------------

namespace {
// A 20 x 20 floor (normal +z) and, along two of its sides, 4 wall points facing -x and 4 facing -y.
PointCloud floor_and_walls() {
  std::vector<Eigen::Vector3f> pts, normals;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) pts.emplace_back(-5 + 0.5f * i, -5 + 0.5f * j, 0), normals.emplace_back(0, 0, 1);
  for (int k = 0; k < 4; ++k) pts.emplace_back(5, -3 + 2.f * k, 0.5f + 0.4f * k), normals.emplace_back(-1, 0, 0);
  for (int k = 0; k < 4; ++k) pts.emplace_back(-3 + 2.f * k, 5, 0.5f + 0.4f * k), normals.emplace_back(0, -1, 0);
  PointCloud c = cloud_of(pts);
  c.normals.resize(3, c.size());
  for (Index i = 0; i < c.size(); ++i) c.normals.col(i) = normals[static_cast<size_t>(i)];
  return c;
}
}  // namespace

TEST(CovarianceSampling, KeepsThePointsThatConstrainEveryTranslation) {
  // Only the walls constrain x and y: a random 12 of 408 points would hold 0.24 of them, covariance sampling
  // takes several from each.
  for (TorqueNorm norm : {TorqueNorm::None, TorqueNorm::Average, TorqueNorm::Max}) {
    const PointCloud out = run(CovarianceSamplingFilter(12, norm), floor_and_walls());
    ASSERT_EQ(out.size(), 12);
    const std::vector<int> ids = ids_of(out);
    EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
    EXPECT_EQ(std::set<int>(ids.begin(), ids.end()).size(), 12u);
    const int walls = count_at_least(ids, 400), y_wall = count_at_least(ids, 404);
    EXPECT_GE(walls - y_wall, 2) << static_cast<int>(norm);
    EXPECT_GE(y_wall, 2) << static_cast<int>(norm);
    EXPECT_EQ(out.normals.col(11), Eigen::Vector3f(0, -1, 0));  // normals kept aligned: the last is a y wall's
  }
}

TEST(CovarianceSampling, DeterministicAndUnchangedWhenAskedForAll) {
  EXPECT_EQ(ids_of(run(CovarianceSamplingFilter(30), floor_and_walls(), 1)),
            ids_of(run(CovarianceSamplingFilter(30), floor_and_walls(), 2)));
  EXPECT_EQ(run(CovarianceSamplingFilter(408), floor_and_walls()).size(), 408);
  const std::string e = error_of(CovarianceSamplingFilter(2), axis_points());
  EXPECT_TRUE(contains(e, "CovarianceSamplingDataPointsFilter") && contains(e, "SurfaceNormalDataPointsFilter")) << e;
}

// --- IncidenceAngle ------------------------------------------------------------------------------------------

TEST(IncidenceAngle, AngleBetweenNormalAndLineOfSight) {
  // Sensor at the origin, points at (2, 0, 0): the line of sight (to the sensor) is -x.
  PointCloud c = cloud_of({{2, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 0, 0}, {0, 0, 0}});
  const float h = std::sqrt(0.5f);
  c.normals.resize(3, 5);
  c.normals << -1, 0, -h, 1, 1, 0, 1, h, 0, 0, 0, 0, 0, 0, 0;
  c.set_descriptor("observationDirections", -c.points);
  const PointCloud out = run(IncidenceAngleFilter(), c);
  const Eigen::MatrixXf& a = out.descriptor("incidenceAngles");
  ASSERT_EQ(a.rows(), 1);
  EXPECT_NEAR(a(0, 0), 0, 1e-6);
  EXPECT_NEAR(a(0, 1), kPi / 2, 1e-6);
  EXPECT_NEAR(a(0, 2), kPi / 4, 1e-6);
  EXPECT_NEAR(a(0, 3), kPi, 1e-6);
  EXPECT_TRUE(std::isnan(a(0, 4)));  // a point at the sensor has no line of sight
}

TEST(IncidenceAngle, MissingInputsNameTheirFilters) {
  PointCloud c = axis_points();
  std::string e = error_of(IncidenceAngleFilter(), c);
  EXPECT_TRUE(contains(e, "IncidenceAngleDataPointsFilter") && contains(e, "SurfaceNormalDataPointsFilter")) << e;
  c.normals = Matrix3Xf::Constant(3, c.size(), 1);
  e = error_of(IncidenceAngleFilter(), c);
  EXPECT_TRUE(contains(e, "observationDirections") && contains(e, "ObservationDirectionDataPointsFilter")) << e;
}

// --- CutAtDescriptorThreshold --------------------------------------------------------------------------------

TEST(CutAtDescriptorThreshold, CutsAboveOrBelowKeepingEqualValues) {
  PointCloud c = cloud_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}});
  Eigen::MatrixXf d(2, 5);
  d << 0.5f, 1, 2, kNaN, 1.5f, 9, 9, 9, 9, 9;  // the second row plays no part
  c.set_descriptor("densities", d);
  EXPECT_EQ(ids_of(run(CutAtDescriptorThresholdFilter("densities", true, 1), c)), (std::vector<int>{0, 1}));
  EXPECT_EQ(ids_of(run(CutAtDescriptorThresholdFilter("densities", false, 1), c)), (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(ids_of(run(CutAtDescriptorThresholdFilter("id", false, 3), c)), (std::vector<int>{3, 4}));
}

TEST(CutAtDescriptorThreshold, MissingDescriptorNamesItAndItsMaker) {
  std::string e = error_of(CutAtDescriptorThresholdFilter("densities"), axis_points());
  EXPECT_TRUE(contains(e, "CutAtDescriptorThresholdDataPointsFilter") && contains(e, "'densities'") &&
              contains(e, "SurfaceNormalDataPointsFilter (keepDensities: 1)"))
      << e;
  e = error_of(CutAtDescriptorThresholdFilter("none"), axis_points());  // the default name
  EXPECT_TRUE(contains(e, "'none'") && contains(e, "AddDescriptorDataPointsFilter (descriptorName: none)")) << e;
}

// --- AddDescriptor -------------------------------------------------------------------------------------------

TEST(AddDescriptor, AddsAndOverwritesConstantRows) {
  const PointCloud c = run(AddDescriptorFilter("test_descriptor", {2, 3, 4}), axis_points());
  const Eigen::MatrixXf& d = c.descriptor("test_descriptor");
  ASSERT_EQ(d.rows(), 3);
  ASSERT_EQ(d.cols(), 6);
  for (Index i = 0; i < 6; ++i) EXPECT_EQ(d.col(i), Eigen::Vector3f(2, 3, 4));
  const PointCloud o = run(AddDescriptorFilter("test_descriptor", {-2, -3, -4}), c);
  EXPECT_EQ(o.descriptor("test_descriptor").col(5), Eigen::Vector3f(-2, -3, -4));
  const std::string e = error_of(AddDescriptorFilter("test_descriptor", {1, 2, 3, 4}), c);
  EXPECT_TRUE(contains(e, "test_descriptor") && contains(e, "dimension 3") && contains(e, "dimension 4")) << e;
}

TEST(AddDescriptor, ValuesFromAYamlListAndTheirChecks) {
  const Pipeline p = parse_pipeline(
      "readingDataPointsFilters:\n"
      "  - AddDescriptorDataPointsFilter: {descriptorName: deviation, descriptorDimension: 3, "
      "descriptorValues: [0.0009, 0, -1.5]}\n"
      "errorMinimizer: PointToPointErrorMinimizer\n"
      "transformationCheckers: [CounterTransformationChecker]\n");
  ASSERT_EQ(p.reading_filters.size(), 1u);
  const PointCloud c = run(*p.reading_filters[0], axis_points());
  EXPECT_EQ(c.descriptor("deviation").col(0), Eigen::Vector3f(0.0009f, 0, -1.5f));
  const auto& r = registries().data_filters;
  EXPECT_THROW(r.create("AddDescriptorDataPointsFilter", {{"descriptorDimension", "2"}, {"descriptorValues", "[1]"}}),
               ConfigError);
  EXPECT_THROW(r.create("AddDescriptorDataPointsFilter", {{"descriptorValues", "[x]"}}), ConfigError);
  EXPECT_THROW(r.create("AddDescriptorDataPointsFilter", {{"descriptorValues", "1"}}), ConfigError);
  const std::string e = error_of(*r.create("AddDescriptorDataPointsFilter"), axis_points());  // empty default
  EXPECT_TRUE(contains(e, "descriptorValues")) << e;
}

// --- RemoveSensorBias ----------------------------------------------------------------------------------------

namespace {
// Points at 1 m and 5 m on +x seen from the origin, with the given incidence angles (libpointmatcher's test
// cloud for this filter).
PointCloud biased_points(const std::vector<float>& angles) {
  PointCloud c = cloud_of({{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {5, 0, 0}, {5, 0, 0}, {5, 0, 0}});
  c.set_descriptor("observationDirections", -c.points);
  c.set_descriptor("incidenceAngles", Eigen::Map<const Eigen::RowVectorXf>(angles.data(), 6));
  return c;
}
}  // namespace

TEST(RemoveSensorBias, RangeCorrectionOfBothSensors) {
  const float d45 = static_cast<float>(kPi / 4), d85 = static_cast<float>(85 * kPi / 180);
  const PointCloud c = biased_points({0, d45, d85, 0, d45, d85});
  // |p| - |p corrected|, as libpointmatcher's own test expects them (0 at normal incidence, in closed form).
  const double lms[] = {0, -0.0015156, -0.059276, 0, -0.002311, -0.163689};
  const double hdl[] = {0, -0.002945, -0.075866, 0, -0.002998, -0.082777};
  for (LidarModel m : {LidarModel::SickLms1xx, LidarModel::VelodyneHdl32E}) {
    const PointCloud out = run(RemoveSensorBiasFilter(m), c);
    ASSERT_EQ(out.size(), 6);
    for (Index i = 0; i < 6; ++i) {
      const double expected = (m == LidarModel::SickLms1xx ? lms : hdl)[i];
      EXPECT_NEAR(c.points.col(i).norm() - out.points.col(i).norm(), expected, 2e-5) << i;
      EXPECT_EQ(out.points(1, i), 0.f);  // moved along the line of sight only
      EXPECT_EQ(out.points(2, i), 0.f);
    }
  }
}

TEST(RemoveSensorBias, RemovesUnknownAndGrazingAngles) {
  const PointCloud c = biased_points({0, 0.7854f, kNaN, 0, 0.7854f, static_cast<float>(kPi / 2)});
  EXPECT_EQ(ids_of(run(RemoveSensorBiasFilter(LidarModel::SickLms1xx, 30), c)), (std::vector<int>{0, 3}));
  EXPECT_EQ(ids_of(run(RemoveSensorBiasFilter(LidarModel::SickLms1xx, 88), c)), (std::vector<int>{0, 1, 3, 4}));
}

TEST(RemoveSensorBias, MissingIncidenceAnglesNamesItsFilter) {
  PointCloud c = axis_points();
  c.set_descriptor("observationDirections", -c.points);
  const std::string e = error_of(RemoveSensorBiasFilter(), c);
  EXPECT_TRUE(contains(e, "RemoveSensorBiasDataPointsFilter") && contains(e, "'incidenceAngles'") &&
              contains(e, "IncidenceAngleDataPointsFilter"))
      << e;
}

// --- AngleLimit ----------------------------------------------------------------------------------------------

namespace {
// theta / phi (degrees): 90/0, 90/90, 90/-90, 90/180, 0/0, 180/0, 54.7/45.
PointCloud directions() {
  return cloud_of({{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 1}});
}
}  // namespace

TEST(AngleLimit, RemovesInsideOrOutsideTheClosedWedge) {
  const AngleWedge front{-90, 90, 0, 180};  // x >= 0, boundary included
  EXPECT_EQ(ids_of(run(AngleLimitFilter(front, false), directions())), (std::vector<int>{0, 1, 2, 4, 5, 6}));
  EXPECT_EQ(ids_of(run(AngleLimitFilter(front, true), directions())), (std::vector<int>{3}));
  const AngleWedge upper_octant{0, 90, 0, 60};  // phi in [0, 90], theta in [0, 60]
  EXPECT_EQ(ids_of(run(AngleLimitFilter(upper_octant, false), directions())), (std::vector<int>{4, 6}));
}

TEST(AngleLimit, DefaultsKeepEverythingOrNothing) {
  const auto& r = registries().data_filters;
  EXPECT_EQ(run(*r.create("AngleLimitDataPointsFilter"), directions()).size(), 7);
  EXPECT_EQ(run(*r.create("AngleLimitDataPointsFilter", {{"removeInside", "0"}}), directions()).size(), 0);
}

// --- All eight -----------------------------------------------------------------------------------------------

TEST(SamplingFilters, EmptyCloudPassesThrough) {
  PointCloud c;
  c.points.resize(3, 0);
  c.set_descriptor("observationDirections", Eigen::MatrixXf(3, 0));
  for (auto s : {OctreeSampling::First, OctreeSampling::Random, OctreeSampling::Centroid, OctreeSampling::Medoid})
    c = run(octree(1, 0, s), c);
  c = run(NormalSpaceFilter(), c);
  c = run(CovarianceSamplingFilter(), c);
  c = run(IncidenceAngleFilter(), c);
  c = run(CutAtDescriptorThresholdFilter("incidenceAngles"), c);
  c = run(AddDescriptorFilter("deviation", {1, 2}), c);
  c = run(RemoveSensorBiasFilter(), c);
  c = run(AngleLimitFilter({-90, 90, 0, 180}), c);
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.descriptor("deviation").rows(), 2);
}

// Each subsampler, as the reading's only filter, leaves enough of the room to recover a known pose.
TEST(SamplingFilters, SubsampledReadingRegistersTheRoom) {
  const PointCloud ref = test::make_room(15000, 3);
  PointCloud read = test::make_room(15000, 4);
  const Eigen::Isometry3d truth = test::random_transform(5, 0.2, 4);
  read.transform(truth.inverse());
  for (const std::string filter :
       {"OctreeGridDataPointsFilter: {maxPointByNode: 8, samplingMethod: 2}",
        "NormalSpaceDataPointsFilter: {nbSample: 2000}", "CovarianceSamplingDataPointsFilter: {nbSample: 2000}"}) {
    const Icp icp(
        parse_pipeline("readingDataPointsFilters:\n  - " + filter +
                       "\nerrorMinimizer: PointToPlaneErrorMinimizer\n"
                       "transformationCheckers:\n"
                       "  - DifferentialTransformationChecker: {minDiffRotErr: 0.00001, minDiffTransErr: 0.00001}\n"
                       "  - CounterTransformationChecker: {maxIterationCount: 60}\n"));
    const Result r = icp(read, ref, Eigen::Isometry3d::Identity());
    ASSERT_TRUE(r.ok()) << filter << ": " << r.message;
    EXPECT_LT(translation_error(truth, r.transform), 0.01) << filter;
    EXPECT_LT(rotation_error(truth, r.transform), 0.2) << filter;
  }
}
