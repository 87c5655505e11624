// Degenerate geometry and values: every case has a defined answer — a clear robicp::Error, or a Result
// flagged Failed or degenerate — and never a non-finite transform reported as converged.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using namespace robicp::test;
using ::testing::HasSubstr;

namespace {

const std::string kCheckers = R"(
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 0.00001, minDiffTransErr: 0.00001, smoothLength: 2}
  - CounterTransformationChecker: {maxIterationCount: 60}
)";

// Clouds that carry their own normals; no data filters, so the geometry reaches the minimizer unchanged.
Pipeline bare_pipeline(const std::string& minimizer, const std::string& extra = "") {
  return parse_pipeline("matcher: {KDTreeMatcher: {knn: 1}}\nerrorMinimizer: " + minimizer + "\n" + extra + kCheckers,
                        "<test>");
}
Pipeline point_to_plane(const std::string& extra = "") { return bare_pipeline("PointToPlaneErrorMinimizer", extra); }
Pipeline point_to_point(const std::string& extra = "") { return bare_pipeline("PointToPointErrorMinimizer", extra); }

// The invariant of this file: a confident answer is a finite one.
void expect_never_nan_converged(const Result& r) {
  EXPECT_FALSE(r.status == Status::Converged && !r.transform.matrix().allFinite()) << r.message;
  EXPECT_TRUE(r.transform.matrix().allFinite()) << to_string(r.status) << ": " << r.message;
}

void expect_failed_or_degenerate(const Result& r) {
  ::testing::Test::RecordProperty("answer", std::string(to_string(r.status)) + (r.degenerate ? ", degenerate" : "") +
                                                ": " + r.message);  // in --gtest_output=xml
  expect_never_nan_converged(r);
  EXPECT_TRUE(r.status == Status::Failed || r.degenerate) << to_string(r.status) << ": " << r.message;
  EXPECT_FALSE(r.message.empty());
}

PointCloud from_points(const Matrix3Xf& points) {
  PointCloud c;
  c.points = points;
  return c;
}

// n points uniform on the square [-half, half]^2 of the plane z = 0, normals +z.
PointCloud make_plane(int n, float half, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    c.points.col(i) = Eigen::Vector3f(static_cast<float>(rng.uniform(-half, half)),
                                      static_cast<float>(rng.uniform(-half, half)), 0.f);
    c.normals.col(i) = Eigen::Vector3f::UnitZ();
  }
  return c;
}

// A corridor along x, 40 m long: walls y = +-1 (1.5 m high) and a floor, exact normals. Nothing fixes x.
PointCloud make_corridor(int n, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const float x = static_cast<float>(rng.uniform(-20, 20));
    const int surface = i % 3;
    if (surface == 2) {
      c.points.col(i) = Eigen::Vector3f(x, static_cast<float>(rng.uniform(-1, 1)), 0.f);
      c.normals.col(i) = Eigen::Vector3f::UnitZ();
    } else {
      const float y = surface == 0 ? -1.f : 1.f;
      c.points.col(i) = Eigen::Vector3f(x, y, static_cast<float>(rng.uniform(0, 1.5)));
      c.normals.col(i) = Eigen::Vector3f(0.f, -y, 0.f);
    }
  }
  return c;
}

// `cloud` seen from `truth`: the reading that `truth` maps back onto `cloud`.
PointCloud seen_from(PointCloud cloud, const Eigen::Isometry3d& truth) {
  cloud.transform(truth.inverse());
  return cloud;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

}  // namespace

// ---- empty, one point, identical points ----

TEST(Degenerate, EmptyReferenceIsAnError) {
  const Icp icp(default_pipeline());
  try {
    icp.prepare_reference(PointCloud{});
    FAIL() << "an empty reference was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("reference is empty"));
  }
}

TEST(Degenerate, EmptyReadingFails) {
  const Icp icp(default_pipeline());
  const Result r = icp(PointCloud{}, make_room(3000, 1));
  EXPECT_EQ(r.status, Status::Failed);
  EXPECT_THAT(r.message, HasSubstr("reading is empty"));
  expect_never_nan_converged(r);
}

TEST(Degenerate, OnePointReadingIsFlagged) {
  const PointCloud room = make_room(3000, 1);
  const Result r = Icp(point_to_plane())(from_points(room.points.leftCols(1)), room, translation(0.05, 0, 0));
  expect_failed_or_degenerate(r);
  EXPECT_THAT(r.message, HasSubstr("unobservable"));
}

TEST(Degenerate, OnePointReferenceIsFlaggedOrAnError) {
  const PointCloud room = make_room(3000, 1);
  PointCloud one = from_points(room.points.leftCols(1));
  one.normals = room.normals.leftCols(1);
  const Result r = Icp(point_to_plane())(room, one);
  expect_failed_or_degenerate(r);
  // The default pipeline estimates normals from 20 neighbours a single point does not have.
  try {
    expect_failed_or_degenerate(Icp(default_pipeline())(room, one));
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("normals"));
  }
}

TEST(Degenerate, IdenticalPointsGiveTranslationOnly) {
  const Matrix3Xf same = Eigen::Vector3f(1, 2, 3).replicate(1, 100);
  const Result r = Icp(point_to_point())(from_points(same), from_points(same), translation(0.2, -0.1, 0.3));
  expect_failed_or_degenerate(r);
  EXPECT_THAT(r.message, HasSubstr("coincide"));
  if (r.ok()) {
    EXPECT_LT(translation_error(Eigen::Isometry3d::Identity(), r.transform), 1e-4);
  }
}

TEST(Degenerate, IdenticalPointsWithDefaultPipeline) {
  const Matrix3Xf same = Eigen::Vector3f(1, 2, 3).replicate(1, 100);
  try {
    expect_failed_or_degenerate(Icp(default_pipeline())(from_points(same), from_points(same)));
  } catch (const Error& e) {  // no surface, so no reference normals
    EXPECT_THAT(e.what(), HasSubstr("normal"));
  }
}

// ---- lines, planes, corridors: unobservable directions are flagged ----

TEST(Degenerate, CollinearPointsAreFlagged) {
  Matrix3Xf line(3, 200);
  for (int i = 0; i < 200; ++i) line.col(i) = Eigen::Vector3f(0.05f * static_cast<float>(i), 0, 0);
  const Result r = Icp(point_to_point())(from_points(line), from_points(line), translation(0, 0.1, 0.05));
  expect_failed_or_degenerate(r);
  EXPECT_THAT(r.message, HasSubstr("collinear"));
}

TEST(Degenerate, SinglePlaneIsFlaggedAndKeepsItsNormalOffset) {
  const PointCloud plane = make_plane(5000, 5, 1);
  const Eigen::Isometry3d truth = translation(0.2, 0.3, 0.1);
  const Result r = Icp(point_to_plane())(seen_from(make_plane(5000, 5, 2), truth), plane);
  expect_failed_or_degenerate(r);
  EXPECT_THAT(r.message, HasSubstr("normal to (0.00, 0.00, 1.00)"));
  // What the plane does observe (the offset along its normal) is right; the rest stays where it started.
  if (r.ok()) {
    EXPECT_NEAR(r.transform.translation().z(), 0.1, 0.01);
  }
}

TEST(Degenerate, CorridorFlagsTheAxisAlongIt) {
  const PointCloud corridor = make_corridor(9000, 1);
  const Eigen::Isometry3d truth = translation(0.5, 0.1, 0.05);
  const Result r = Icp(point_to_plane())(seen_from(make_corridor(9000, 2), truth), corridor);
  expect_failed_or_degenerate(r);
  EXPECT_THAT(r.message, HasSubstr("translation along (1.00, 0.00, 0.00) unobservable"));
  if (r.ok()) {
    EXPECT_NEAR(r.transform.translation().y(), 0.1, 0.01);
    EXPECT_NEAR(r.transform.translation().z(), 0.05, 0.01);
  }
}

// ---- non-finite values ----

PointCloud room_with_non_finite(std::uint64_t seed) {
  PointCloud c = make_room(4000, seed);
  c.points(0, 3) = std::numeric_limits<float>::quiet_NaN();
  c.points(1, 10) = std::numeric_limits<float>::infinity();
  c.points(2, 20) = -std::numeric_limits<float>::infinity();
  c.normals(0, 30) = std::numeric_limits<float>::quiet_NaN();
  return c;
}

TEST(Degenerate, RemoveNaNFilterRemovesNonFinitePointsAndRegistrationConverges) {
  const PointCloud reference = room_with_non_finite(1);
  EXPECT_EQ(reference.count_non_finite(), 3);
  const std::string remove_nan = "readingDataPointsFilters: [RemoveNaNDataPointsFilter]\n"
                                 "referenceDataPointsFilters: [RemoveNaNDataPointsFilter]\n";
  const Icp icp(point_to_plane(remove_nan));
  EXPECT_EQ(icp.prepare_reference(reference)->cloud.count_non_finite(), 0);
  const Eigen::Isometry3d truth = random_transform(5, 0.2, 5);
  const Result r = icp(seen_from(room_with_non_finite(2), truth), reference);
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.degenerate) << r.message;
  expect_never_nan_converged(r);
  EXPECT_LT(translation_error(truth, r.transform), 0.01);
}

TEST(Degenerate, NonFiniteCoordinatesWithoutRemoveNaNNeverGiveNaN) {
  for (const Pipeline& p : {point_to_plane(), point_to_point(), default_pipeline()}) {
    try {
      const Result r = Icp(p)(room_with_non_finite(2), room_with_non_finite(1));
      expect_never_nan_converged(r);
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("finite"));
    }
  }
}

// ---- far from the origin: the reference is centred, so float precision holds ----

TEST(Degenerate, RoomMillionMetresAwayRegistersWithinCentimetres) {
  const Eigen::Isometry3d far = translation(1e6, -1e6, 1e6);
  PointCloud reference = make_room(20000, 1), reading = make_room(20000, 2);
  const Eigen::Isometry3d truth = random_transform(3, 0.3, 5);
  reference.transform(far);
  reading.transform(far * truth.inverse());
  const Result r = Icp(point_to_plane())(reading, reference);
  EXPECT_EQ(r.status, Status::Converged) << r.message;
  // Compared in the room's frame: a 1e-6 rad rotation error would move the far-away origin by a metre.
  const Eigen::Isometry3d local = far.inverse() * r.transform * far;
  EXPECT_LT(translation_error(truth, local), 0.05);  // floats at 1e6 m are 6.25 cm apart
  EXPECT_LT(rotation_error(truth, local), 0.002);
}

// ---- matcher reach and outlier weights ----

TEST(Degenerate, NoNeighbourWithinMaxDistFails) {
  const Pipeline p =
      parse_pipeline("matcher: {KDTreeMatcher: {knn: 1, maxDist: 0.5}}\nerrorMinimizer: PointToPlaneErrorMinimizer\n" +
                         kCheckers,
                     "<test>");
  const PointCloud room = make_room(3000, 1);
  const Result r = Icp(p)(room, room, translation(100, 0, 0));
  EXPECT_EQ(r.status, Status::Failed);
  EXPECT_THAT(r.message, HasSubstr("maxDist"));
  expect_never_nan_converged(r);
}

TEST(Degenerate, EveryWeightZeroFails) {
  const Icp icp(point_to_plane("outlierFilters: [{MaxDistOutlierFilter: {maxDist: 0.000001}}]\n"));
  const PointCloud room = make_room(3000, 1);
  const Result r = icp(make_room(3000, 2), room, translation(0.3, 0, 0));
  EXPECT_EQ(r.status, Status::Failed);
  EXPECT_THAT(r.message, HasSubstr("rejected"));
  expect_never_nan_converged(r);
}

// ---- parameters out of range are ConfigErrors naming the parameter ----

void expect_config_error(const std::string& yaml, const std::string& parameter) {
  try {
    parse_pipeline(yaml, "<test>");
    FAIL() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(parameter)) << yaml;
  }
}

TEST(Degenerate, ZeroOrNegativeCountsAreConfigErrors) {
  const std::string tail = "errorMinimizer: PointToPointErrorMinimizer\n" + kCheckers;
  expect_config_error("matcher: {KDTreeMatcher: {knn: 0}}\n" + tail, "knn");
  expect_config_error("matcher: {KDTreeMatcher: {knn: -3}}\n" + tail, "knn");
  expect_config_error("matcher: {KDTreeMatcher: {maxDist: -1}}\n" + tail, "maxDist");
  expect_config_error("readingDataPointsFilters: [{SurfaceNormalDataPointsFilter: {knn: 0}}]\n" + tail, "knn");
  expect_config_error("readingDataPointsFilters: [{SurfaceNormalDataPointsFilter: {knn: -20}}]\n" + tail, "knn");
  expect_config_error("readingDataPointsFilters: [{RandomSamplingDataPointsFilter: {prob: -0.5}}]\n" + tail, "prob");
  expect_config_error("errorMinimizer: PointToPointErrorMinimizer\ntransformationCheckers:\n"
                      "  - CounterTransformationChecker: {maxIterationCount: -1}\n",
                      "maxIterationCount");
  expect_config_error("errorMinimizer: PointToPointErrorMinimizer\ntransformationCheckers:\n"
                      "  - DifferentialTransformationChecker: {smoothLength: 0}\n",
                      "smoothLength");
}

TEST(Degenerate, TrimRatioZeroIsAConfigError) {
  expect_config_error("outlierFilters: [{TrimmedDistOutlierFilter: {ratio: 0}}]\n"
                      "errorMinimizer: PointToPointErrorMinimizer\n" + kCheckers,
                      "ratio");
}

TEST(Degenerate, NonFiniteParametersAreConfigErrors) {
  const std::string tail = "errorMinimizer: PointToPointErrorMinimizer\n" + kCheckers;
  expect_config_error("outlierFilters: [{TrimmedDistOutlierFilter: {ratio: .nan}}]\n" + tail, "ratio");
  expect_config_error("outlierFilters: [{RobustOutlierFilter: {robustFct: cauchy, tuning: .nan}}]\n" + tail, "tuning");
  expect_config_error("outlierFilters: [{MaxDistOutlierFilter: {maxDist: .nan}}]\n" + tail, "maxDist");
}
