// The consensus reference of a pair without ground truth (tune/consensus.hpp), against the truth the test knows.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/tune/consensus.hpp"
#include "robicp/util/random.hpp"
#include "robicp/util/transform_file.hpp"
#include "support/test_support.hpp"

namespace robicp {
namespace {

constexpr double kDeg = 180 / 3.14159265358979323846;

Eigen::Isometry3d truth() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.8, -0.4, 0.1);
  return t;
}

// The room sampled twice independently: the reading is the second sampling seen from truth() (reading ->
// reference), with 5 mm noise on both.
struct RoomPair {
  PointCloud reference, reading;
};
RoomPair room_pair(int n) {
  RoomPair p{test::make_room(n, 11), test::make_room(n, 12)};
  p.reading.transform(truth().inverse());
  test::add_noise(p.reference, 0.005, 13);
  test::add_noise(p.reading, 0.005, 14);
  return p;
}

// 0.5 m and 10 degrees.
Eigen::Isometry3d offset() {
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.linear() = Eigen::AngleAxisd(10 / kDeg, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  off.translation() = Eigen::Vector3d(0.3, 0.4, 0).normalized() * 0.5;
  return off;
}
// A start 0.5 m and 10 degrees off the truth.
Eigen::Isometry3d start_off_truth() { return truth() * offset(); }

void expect_near_truth(const tune::Consensus& c, double metres, double degrees) {
  EXPECT_LE(translation_error(truth(), c.transform), metres);
  EXPECT_LE(rotation_error(truth(), c.transform) * kDeg, degrees);
}

TEST(TuneConsensus, WithinOneCentimetreOfTheTruthFromAStartHalfAMetreOff) {
  const RoomPair p = room_pair(6000);
  const tune::Consensus c = tune::consensus_transform(p.reference, p.reading, start_off_truth(), {});
  expect_near_truth(c, 0.01, 0.1);
  EXPECT_EQ(c.total, 14 * 16);  // every paper filter from every start
  EXPECT_GE(c.share(), 0.9) << c.agreeing << " of " << c.total;  // an easy pair: most runs agree
}

TEST(TuneConsensus, SameBitsOnOneAndTwoThreads) {
  const RoomPair p = room_pair(2000);
  tune::ConsensusOptions o;
  o.starts = 6;
  o.filters = {{"Cauchy MAD", 0.8}, {"Trim", 0.68}, {"L2", std::nan("")}, {"Welsch MAD", std::nan("")}};
  o.threads = 1;
  const tune::Consensus one = tune::consensus_transform(p.reference, p.reading, start_off_truth(), o);
  o.threads = 2;
  const tune::Consensus two = tune::consensus_transform(p.reference, p.reading, start_off_truth(), o);
  EXPECT_TRUE(one.transform.matrix() == two.transform.matrix()) << one.transform.matrix() << "\n" << two.transform.matrix();
  EXPECT_EQ(one.agreeing, two.agreeing);
  EXPECT_EQ(one.total, 4 * 6);
}

TEST(TuneConsensus, ThirtyPercentGrossOutliersInTheReading) {
  RoomPair p = room_pair(6000);
  const Index n = p.reading.size(), extra = n * 3 / 7;  // 30 % of the result
  Matrix3Xf points(3, n + extra);
  points.leftCols(n) = p.reading.points;
  Rng rng(15);
  for (Index i = n; i < n + extra; ++i)
    points.col(i) = Eigen::Vector3f(float(rng.uniform(-6, 6)), float(rng.uniform(-5, 5)), float(rng.uniform(-1, 4)));
  p.reading = PointCloud{points, {}, {}};
  tune::ConsensusOptions o;
  o.starts = 8;
  const tune::Consensus c = tune::consensus_transform(p.reference, p.reading, start_off_truth(), o);
  expect_near_truth(c, 0.01, 0.1);
  EXPECT_GE(c.share(), 0.3) << c.agreeing << " of " << c.total;
}

TEST(TuneConsensus, UnrelatedCloudsHaveNoConsensus) {
  // A cloud of uniform random points has no structure to register onto: the finals scatter.
  const PointCloud reference = test::make_room(2000, 11);
  Matrix3Xf points(3, 2000);
  Rng rng(16);
  for (Index i = 0; i < points.cols(); ++i)
    points.col(i) = Eigen::Vector3f(float(rng.uniform(-3, 3)), float(rng.uniform(-3, 3)), float(rng.uniform(0, 3)));
  tune::ConsensusOptions o;
  o.starts = 8;
  try {
    tune::consensus_transform(reference, PointCloud{points, {}, {}}, Eigen::Isometry3d::Identity(), o);
    FAIL() << "a consensus of unrelated clouds";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no consensus of 112 registrations"), std::string::npos) << e.what();
  }
}

TEST(TuneConsensus, UnknownFilterIsAConfigError) {
  const RoomPair p = room_pair(500);
  tune::ConsensusOptions o;
  o.filters = {{"Cauchy MADD", 0.8}};
  EXPECT_THROW(tune::consensus_transform(p.reference, p.reading, Eigen::Isometry3d::Identity(), o), ConfigError);
}

// The real outdoor pair against libpointmatcher's regression transform of its default pipeline
// (icp_data/defaultIdentityDataPointsFilter.ref_trans; the suite's configs spread ~3 cm / 0.3 deg about it), from
// the identity and from a start 0.5 m / 10 deg off that transform. A measurement, about 25 s a start on two
// cores: --gtest_also_run_disabled_tests --gtest_filter='*Outdoor*'.
TEST(TuneConsensus, DISABLED_OutdoorPairAgainstLibpointmatcher) {
  const PointCloud reference = read_cloud(test::data_path("libpointmatcher/outdoor-cloud.00000.vtk"));
  const PointCloud reading = read_cloud(test::data_path("libpointmatcher/outdoor-cloud.00001.vtk"));
  const Eigen::Isometry3d lpm =
      read_transform(test::data_path("libpointmatcher/icp_data/defaultIdentityDataPointsFilter.ref_trans"));
  for (const Eigen::Isometry3d& initial : {Eigen::Isometry3d::Identity(), lpm * offset()}) {
    const auto t0 = std::chrono::steady_clock::now();
    const tune::Consensus c = tune::consensus_transform(reference, reading, initial, {});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double dt = translation_error(lpm, c.transform), dr = rotation_error(lpm, c.transform) * kDeg;
    std::printf("consensus vs libpointmatcher: %.4f m, %.3f deg; %d of %d agree; %.1f s\n%s\n", dt, dr, c.agreeing,
                c.total, seconds, (std::ostringstream() << c.transform.matrix()).str().c_str());
    EXPECT_LE(dt, 0.05);
    EXPECT_LE(dr, 0.5);
  }
}

}  // namespace
}  // namespace robicp
