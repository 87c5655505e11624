// The data filters of libpointmatcher's ICP regression suite: SamplingSurfaceNormal, MaxQuantileOnAxis,
// MaxPointCount, FixStepSampling, DistanceLimit, Shadow, SimpleSensorNoise. Expectations computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "robicp/error.hpp"
#include "robicp/filters/distance_limit.hpp"
#include "robicp/filters/fix_step_sampling.hpp"
#include "robicp/filters/max_point_count.hpp"
#include "robicp/filters/max_quantile_on_axis.hpp"
#include "robicp/filters/sampling_surface_normal.hpp"
#include "robicp/filters/shadow.hpp"
#include "robicp/filters/simple_sensor_noise.hpp"
#include "support/test_support.hpp"

using namespace robicp;

namespace {

using test::cloud_of;
using test::ids_of;

void run(const DataFilter& f, PointCloud& c, std::uint64_t seed = 1) {
  Rng rng(seed);
  f.apply(c, rng);
}

Registry<DataFilter> registry() {
  Registry<DataFilter> r("data filter");
  register_data_filters(r);
  return r;
}

// Two boxes of four points: A, a unit square in the plane z = 0 (columns 0-3); B, a 2 m square in the plane
// x = 10 (columns 4-7). x is the widest side, so knn 4 cuts them apart at the median.
PointCloud two_squares() {
  return cloud_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {10, 0, 0}, {10, 2, 0}, {10, 0, 2}, {10, 2, 2}});
}

SamplingSurfaceNormalOptions boxes_of(int knn, int method) {
  SamplingSurfaceNormalOptions o;
  o.knn = knn;
  o.sampling_method = method;
  return o;
}

// n points / (4/3 pi r^3), r the farthest point from the mean.
float density(int n, double r) { return static_cast<float>(n / (4.0 / 3.0 * M_PI * r * r * r)); }

}  // namespace

// --- SamplingSurfaceNormal -----------------------------------------------------------------------------------

TEST(SamplingSurfaceNormal, BinMethodKeepsEachBoxMeanWithItsPca) {
  SamplingSurfaceNormalOptions o = boxes_of(4, 1);
  o.keep_densities = o.keep_eigen_values = o.keep_eigen_vectors = true;
  PointCloud c = two_squares();
  run(SamplingSurfaceNormalFilter(o), c);
  ASSERT_EQ(c.size(), 2);
  EXPECT_TRUE(c.points.col(0).isApprox(Eigen::Vector3f(0.5f, 0.5f, 0)));
  EXPECT_TRUE(c.points.col(1).isApprox(Eigen::Vector3f(10, 1, 1)));
  EXPECT_NEAR(std::abs(c.normals(2, 0)), 1, 1e-6);  // plane z = 0
  EXPECT_NEAR(std::abs(c.normals(0, 1)), 1, 1e-6);  // plane x = 10
  // Covariances (over n): diag(1/4, 1/4, 0) and diag(0, 1, 1); radii sqrt(1/2) and sqrt(2).
  const Eigen::MatrixXf& ev = c.descriptor("eigValues");
  EXPECT_NEAR(ev(0, 0), 0, 1e-6);
  EXPECT_NEAR(ev(1, 0), 0.25, 1e-6);
  EXPECT_NEAR(ev(2, 1), 1, 1e-6);
  EXPECT_NEAR(c.descriptor("densities")(0, 0), density(4, std::sqrt(0.5)), 1e-4);
  EXPECT_NEAR(c.descriptor("densities")(0, 1), density(4, std::sqrt(2.0)), 1e-5);
  const Eigen::MatrixXf& vec = c.descriptor("eigVectors");
  ASSERT_EQ(vec.rows(), 9);
  EXPECT_NEAR(std::abs(vec(2, 0)), 1, 1e-6);  // first eigenvector (column-major) is the normal
  c.check_consistent();
}

TEST(SamplingSurfaceNormal, BinMethodAveragesOrKeepsTheLowestColumnsDescriptors) {
  PointCloud c = two_squares();
  run(SamplingSurfaceNormalFilter(boxes_of(4, 1)), c);
  EXPECT_FLOAT_EQ(c.descriptor("id")(0, 0), 1.5f);  // (0 + 1 + 2 + 3) / 4
  EXPECT_FLOAT_EQ(c.descriptor("id")(0, 1), 5.5f);
  SamplingSurfaceNormalOptions o = boxes_of(4, 1);
  o.average_existing_descriptors = false;
  PointCloud d = two_squares();
  run(SamplingSurfaceNormalFilter(o), d);
  EXPECT_EQ(ids_of(d), (std::vector<int>{0, 4}));
}

TEST(SamplingSurfaceNormal, SplitGivesTheLargerHalfToTheLowSide) {
  // Five points on x, knn 3: {0, 1, 2} and {3, 4}; no eigen descriptor, so the flat boxes are kept.
  SamplingSurfaceNormalOptions o = boxes_of(3, 1);
  o.keep_normals = false;
  PointCloud c = cloud_of({{4, 0, 0}, {0, 0, 0}, {3, 0, 0}, {1, 0, 0}, {2, 0, 0}});
  run(SamplingSurfaceNormalFilter(o), c);
  ASSERT_EQ(c.size(), 2);
  EXPECT_FLOAT_EQ(c.points(0, 0), 3.5f);  // the box {4, 3} is represented by column 0
  EXPECT_FLOAT_EQ(c.points(0, 1), 1.0f);  // the box {0, 1, 2}, by column 1
}

TEST(SamplingSurfaceNormal, DropsBoxesWithoutSurfaceOrWiderThanMaxBoxDim) {
  // Four boxes along x: the squares A (0-3) and B (4-7), four collinear points (8-11), a unit square D in the
  // plane x = 30 (12-15).
  const PointCloud c = cloud_of({{0, 0, 0},
                                 {1, 0, 0},
                                 {0, 1, 0},
                                 {1, 1, 0},
                                 {10, 0, 0},
                                 {10, 2, 0},
                                 {10, 0, 2},
                                 {10, 2, 2},
                                 {20, 0, 0},
                                 {21, 0, 0},
                                 {22, 0, 0},
                                 {23, 0, 0},
                                 {30, 0, 0},
                                 {30, 1, 0},
                                 {30, 0, 1},
                                 {30, 1, 1}});
  SamplingSurfaceNormalOptions o = boxes_of(4, 0);
  o.ratio = 1;
  PointCloud a = c;
  run(SamplingSurfaceNormalFilter(o), a);
  EXPECT_EQ(ids_of(a), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 12, 13, 14, 15}));  // the line has no normal
  o.max_box_dim = 1.5f;                                                              // B is 2 m wide
  PointCloud b = c;
  run(SamplingSurfaceNormalFilter(o), b);
  EXPECT_EQ(ids_of(b), (std::vector<int>{0, 1, 2, 3, 12, 13, 14, 15}));
  o.keep_normals = false;  // no eigen descriptor: the line stays
  o.max_box_dim = std::numeric_limits<float>::infinity();
  PointCloud d = c;
  run(SamplingSurfaceNormalFilter(o), d);
  EXPECT_EQ(d.size(), 16);
}

TEST(SamplingSurfaceNormal, RandomMethodKeepsAboutRatioWithTheBoxNormals) {
  Rng gen(3);
  PointCloud c;
  c.points.resize(3, 20000);
  for (Index i = 0; i < c.size(); ++i)
    c.points.col(i) =
        Eigen::Vector3f(static_cast<float>(gen.uniform(0, 50)), static_cast<float>(gen.uniform(0, 50)), 0);
  SamplingSurfaceNormalOptions o = boxes_of(10, 0);
  o.ratio = 0.3;
  PointCloud a = c, b = c;
  run(SamplingSurfaceNormalFilter(o), a, 7);
  run(SamplingSurfaceNormalFilter(o), b, 7);
  EXPECT_NEAR(static_cast<double>(a.size()) / 20000, 0.3, 0.015);  // binomial sd 0.0032
  EXPECT_EQ(a.points, b.points);                                   // same seed, same sample
  for (Index i = 0; i < a.size(); ++i) ASSERT_NEAR(std::abs(a.normals(2, i)), 1, 1e-5) << i;
}

TEST(SamplingSurfaceNormal, DropsNonFinitePoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  PointCloud c = cloud_of({{0, 0, 0}, {1, 0, 0}, {nan, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  SamplingSurfaceNormalOptions o = boxes_of(4, 0);
  o.ratio = 1;
  run(SamplingSurfaceNormalFilter(o), c);
  EXPECT_EQ(ids_of(c), (std::vector<int>{0, 1, 3, 4}));
  EXPECT_TRUE(c.normals.allFinite());
}

TEST(SamplingSurfaceNormal, ParametersAsLibpointmatcherDeclaresThem) {
  const Registry<DataFilter> r = registry();
  const auto* spec = r.find("SamplingSurfaceNormalDataPointsFilter");
  ASSERT_NE(spec, nullptr);
  const Params p = spec->validate({});
  EXPECT_EQ(p.get_double("ratio"), 0.5);
  EXPECT_EQ(p.get_int("knn"), 7);
  EXPECT_EQ(p.get_int("samplingMethod"), 0);
  EXPECT_TRUE(std::isinf(p.get_double("maxBoxDim")));
  EXPECT_TRUE(p.get_bool("averageExistingDescriptors"));
  EXPECT_TRUE(p.get_bool("keepNormals"));
  EXPECT_THROW(spec->validate({{"knn", "2"}}), ConfigError);
  EXPECT_THROW(spec->validate({{"samplingMethod", "2"}}), ConfigError);
  EXPECT_THROW(spec->validate({{"ratio", "0"}}), ConfigError);
}

// --- MaxQuantileOnAxis ---------------------------------------------------------------------------------------

PointCloud ten_on_x() {
  return cloud_of(
      {{7, 0, 0}, {2, 0, 0}, {9, 0, 0}, {0, 0, 0}, {5, 0, 0}, {3, 0, 0}, {8, 0, 0}, {1, 0, 0}, {6, 0, 0}, {4, 0, 0}});
}

TEST(MaxQuantileOnAxis, RemovesBeyondOrUnderTheQuantile) {
  PointCloud c = ten_on_x();  // ratio 0.72: floor(7.2) = 7, the limit is x = 7, kept x < 7 in cloud order
  run(MaxQuantileOnAxisFilter(0, 0.72, true), c);
  EXPECT_EQ(ids_of(c), (std::vector<int>{1, 3, 4, 5, 7, 8, 9}));
  PointCloud d = ten_on_x();  // ratio 0.25, under: 10 - floor(7.5) = 3, the limit is x = 3, kept x > 3
  run(MaxQuantileOnAxisFilter(0, 0.25, false), d);
  EXPECT_EQ(ids_of(d), (std::vector<int>{0, 2, 4, 6, 8, 9}));
  PointCloud e = ten_on_x();  // another axis: all y are 0, none is below the limit
  run(MaxQuantileOnAxisFilter(1, 0.5, true), e);
  EXPECT_EQ(e.size(), 0);
}

// --- MaxPointCount -------------------------------------------------------------------------------------------

TEST(MaxPointCount, CutsToMaxCountDistinctPointsInCloudOrder) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(static_cast<float>(i), 0, 0);
  PointCloud c = cloud_of(pts);
  run(MaxPointCountFilter(30, 1), c, 5);
  const std::vector<int> ids = ids_of(c);
  ASSERT_EQ(ids.size(), 30u);
  for (size_t i = 1; i < ids.size(); ++i) EXPECT_LT(ids[i - 1], ids[i]);
  PointCloud same = cloud_of(pts), other = cloud_of(pts);
  run(MaxPointCountFilter(30, 1), same, 5);
  run(MaxPointCountFilter(30, 2), other, 5);
  EXPECT_EQ(ids_of(same), ids);
  EXPECT_NE(ids_of(other), ids);  // the seed parameter changes the sample
  PointCloud small = cloud_of(pts);
  run(MaxPointCountFilter(100, 1), small);
  EXPECT_EQ(small.size(), 100);  // not above maxCount: untouched
}

// --- FixStepSampling -----------------------------------------------------------------------------------------

TEST(FixStepSampling, KeepsOneInStartStepFromARandomPhase) {
  std::vector<Eigen::Vector3f> pts(25, Eigen::Vector3f::Zero());
  std::set<int> phases;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    PointCloud c = cloud_of(pts);
    run(FixStepSamplingFilter(10, 2, 0.5), c, seed);  // endStep and stepMult do not change one application
    const std::vector<int> ids = ids_of(c);
    ASSERT_FALSE(ids.empty());
    const int phase = ids[0];
    ASSERT_LT(phase, 10);
    ASSERT_EQ(ids.size(), phase < 5 ? 3u : 2u);
    for (size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], phase + 10 * static_cast<int>(i));
    phases.insert(phase);
  }
  EXPECT_EQ(phases.size(), 10u);
}

// --- DistanceLimit -------------------------------------------------------------------------------------------

TEST(DistanceLimit, RemovesInsideOrBeyondTheLimit) {
  const auto make = [] { return cloud_of({{0.5f, 0, 0}, {0, -1.5f, 0}, {0, 0, 3}, {0, 0, -2}}); };
  PointCloud in = make(), out = make(), axis = make(), neg = make();
  run(DistanceLimitFilter(-1, 1, true), in);
  EXPECT_EQ(ids_of(in), (std::vector<int>{1, 2, 3}));
  run(DistanceLimitFilter(-1, -2, false), out);  // radial: |dist| is used
  EXPECT_EQ(ids_of(out), (std::vector<int>{0, 1}));
  run(DistanceLimitFilter(2, -1, true), axis);  // keep z > -1
  EXPECT_EQ(ids_of(axis), (std::vector<int>{0, 1, 2}));
  run(DistanceLimitFilter(2, 0, false), neg);  // keep z < 0
  EXPECT_EQ(ids_of(neg), (std::vector<int>{3}));
}

// --- Shadow --------------------------------------------------------------------------------------------------

TEST(Shadow, RemovesNormalsNearlyPerpendicularToTheLineOfSight) {
  PointCloud c = cloud_of({{2, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 0, 0}, {0, 0, 0}, {0, 3, 0}});
  c.normals.resize(3, 6);
  c.normals << 1, 0, std::sin(0.05f), 3 * std::sin(0.2f), 1, 0,  //
      0, 1, std::cos(0.05f), 3 * std::cos(0.2f), 0, -1,          //
      0, 0, 0, 0, 0, 0;
  run(ShadowFilter(0.1), c);
  // Kept: facing the sensor (0), 0.2 rad from perpendicular (3, normal not unit), facing away (5). Removed:
  // perpendicular (1), 0.05 rad from it (2), the point at the origin (4).
  EXPECT_EQ(ids_of(c), (std::vector<int>{0, 3, 5}));
}

TEST(Shadow, NeedsNormals) {
  PointCloud c = cloud_of({{1, 0, 0}});
  try {
    run(ShadowFilter(0.1), c);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ShadowDataPointsFilter needs normals"), std::string::npos) << what;
    EXPECT_NE(what.find("SurfaceNormalDataPointsFilter"), std::string::npos) << what;
  }
}

// --- SimpleSensorNoise ---------------------------------------------------------------------------------------

TEST(SimpleSensorNoise, NoiseRadiusOfEachSensorModel) {
  const auto noise_at = [](NoiseSensor s, float range) {
    PointCloud c = cloud_of({{0, range * 0.6f, range * 0.8f}});
    run(SimpleSensorNoiseFilter(s, 2), c);
    return c.descriptor("simpleSensorNoise")(0, 0);
  };
  EXPECT_NEAR(noise_at(NoiseSensor::SickLms1xx, 10), 0.0068 * 10 + 0.0008, 1e-6);  // beam footprint
  EXPECT_NEAR(noise_at(NoiseSensor::SickLms1xx, 1), 0.012, 1e-7);                  // depth noise floor
  EXPECT_NEAR(noise_at(NoiseSensor::HokuyoUrg04lx, 100), 0.0013 * 100 + 0.0001, 1e-6);
  EXPECT_NEAR(noise_at(NoiseSensor::HokuyoUtm30lx, 10), 0.018, 1e-7);
  EXPECT_NEAR(noise_at(NoiseSensor::Kinect, 2), 0.5 * 0.00285 * 4, 1e-7);
  EXPECT_NEAR(noise_at(NoiseSensor::SickTim3xx, 1), 0.004, 1e-7);
  EXPECT_NEAR(noise_at(NoiseSensor::SickTim3xx, 10), 0.0053 * 10 - 0.0092, 1e-6);
  EXPECT_THROW(registry().create("SimpleSensorNoiseDataPointsFilter", {{"sensorType", "5"}}), ConfigError);
  EXPECT_THROW(registry().create("SimpleSensorNoiseDataPointsFilter", {{"gain", "0.5"}}), ConfigError);
}

TEST(FiltersSuite, EveryFilterUnderItsLibpointmatcherName) {
  const Registry<DataFilter> r = registry();
  for (const char* name :
       {"SamplingSurfaceNormalDataPointsFilter", "MaxQuantileOnAxisDataPointsFilter", "MaxPointCountDataPointsFilter",
        "FixStepSamplingDataPointsFilter", "DistanceLimitDataPointsFilter", "ShadowDataPointsFilter",
        "SimpleSensorNoiseDataPointsFilter"})
    EXPECT_EQ(r.create(name)->name(), name);
}
