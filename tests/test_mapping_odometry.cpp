// The odometry preset's parts: the adaptive gate equals its closed form, deskewing undoes a constant-velocity
// sweep exactly, and the preset maps the simulated route's first scans with less than 1 % drift.
#include <gtest/gtest.h>

#include <cmath>

#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"
#include "robicp/mapping/adaptive_gate.hpp"
#include "robicp/mapping/deskew.hpp"
#include "robicp/mapping/odometry_preset.hpp"
#include "robicp/mapping/trajectory.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using namespace robicp::mapping;

namespace {
Eigen::Isometry3d moved(double x, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0, 0);
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}
}  // namespace

TEST(AdaptiveGate, StartsAtItsInitialValueThenThreeRmsOfTheCorrections) {
  GateOptions o;
  o.max_range = 50;
  AdaptiveGate gate(o);
  EXPECT_DOUBLE_EQ(gate.distance(), o.initial);
  const Eigen::Isometry3d prior = moved(3, 10);
  gate.update(prior, prior * moved(0.05, 0));  // 5 cm: below min_motion, no evidence
  EXPECT_DOUBLE_EQ(gate.distance(), o.initial);
  gate.update(prior, prior * moved(0.3, 0));
  gate.update(prior, prior * moved(0, 1));
  const double rot = 2 * 50 * std::sin(0.5 * M_PI / 180);  // the chord 1 deg sweeps at 50 m
  EXPECT_NEAR(correction_displacement(moved(0, 1), 50), rot, 1e-12);
  EXPECT_NEAR(gate.distance(), 3 * std::sqrt((0.3 * 0.3 + rot * rot) / 2), 1e-12);
  EXPECT_THROW(AdaptiveGate(GateOptions{0, 0.1, 100, 3}), Error);
}

TEST(Deskew, Se3ExpInvertsLogAndHalvesCompose) {
  const Eigen::Isometry3d T = test::random_transform(7, 1.5, 40.0);
  const Eigen::Matrix<double, 6, 1> xi = se3_log(T);
  EXPECT_LT((se3_exp(xi).matrix() - T.matrix()).norm(), 1e-12);
  const Eigen::Isometry3d half = se3_exp(xi / 2);
  EXPECT_LT(((half * half).matrix() - T.matrix()).norm(), 1e-12);
  EXPECT_EQ((se3_exp(Eigen::Matrix<double, 6, 1>::Zero()).matrix() - Eigen::Matrix4d::Identity()).norm(), 0);
}

// A scanner moving at constant velocity measures each world point from where it is at that point's time;
// deskewing with that motion gives every point as seen from the middle of the sweep.
TEST(Deskew, UndoesAConstantVelocitySweep) {
  const Eigen::Isometry3d motion = moved(1.0, 12);  // one sweep: 1 m, 12 deg
  const Eigen::Matrix<double, 6, 1> xi = se3_log(motion);
  Rng rng(3);
  const int n = 500;
  PointCloud scan, truth;
  scan.points.resize(3, n);
  truth.points.resize(3, n);
  Eigen::MatrixXf times(1, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d w(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-2, 4));  // mid-sweep frame
    const double s = static_cast<double>(i) / (n - 1);
    scan.points.col(i) = (se3_exp((s - 0.5) * xi).inverse() * w).cast<float>();
    truth.points.col(i) = w.cast<float>();
    times(0, i) = static_cast<float>(0.1 * s);  // seconds within the sweep (float descriptors: relative times)
  }
  scan.set_descriptor("time", times);
  ASSERT_EQ(time_descriptor(scan), "time");
  const float before = (scan.points - truth.points).colwise().norm().maxCoeff();
  deskew(scan, "time", motion);
  EXPECT_GT(before, 1.0f);
  EXPECT_LT((scan.points - truth.points).colwise().norm().maxCoeff(), 1e-4f);
}

TEST(Deskew, EqualTimesAreLeftAloneAndBadDescriptorsAreErrors) {
  PointCloud scan;
  scan.points = Matrix3Xf::Random(3, 10);
  const Matrix3Xf original = scan.points;
  scan.set_descriptor("time", Eigen::MatrixXf::Constant(1, 10, 5.f));
  deskew(scan, "time", moved(1, 5));
  EXPECT_EQ((scan.points - original).norm(), 0.f);
  EXPECT_THROW(deskew(scan, "t", moved(1, 5)), Error);
  scan.set_descriptor("t", Eigen::MatrixXf::Zero(2, 10));
  try {
    deskew(scan, "t", moved(1, 5));
    FAIL() << "a 2-row time descriptor must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 rows"), std::string::npos) << e.what();
  }
}

// The preset on the first 100 scans (48 m) of the simulated route: corridor, door, park. Each scan's gate is
// the one its predecessors' corrections give.
TEST(OdometryPreset, MapsTheRouteWithLessThanOnePercentDriftAndAdaptsItsGate) {
  const auto route = study::make_route_dataset(1);
  Mapper m(odometry_pipeline(), odometry_mapper_options(MapperOptions{}, 30));
  std::vector<Eigen::Isometry3d> est, truth;
  for (int i = 0; i < 100; ++i) {
    const ScanRecord& r = m.add(route->scan(i), i == 0 ? route->pose(0) : m.predict());
    ASSERT_TRUE(r.status != "failed" && r.status != "rejected") << "scan " << i << ": " << r.message;
    EXPECT_FALSE(r.deskewed) << "the simulator's scans have no per-point times";
    est.push_back(r.pose);
    truth.push_back(route->pose(i));
  }
  AdaptiveGate replay(*odometry_mapper_options(MapperOptions{}, 30).gate);
  for (size_t i = 1; i < m.records().size(); ++i) {
    EXPECT_DOUBLE_EQ(m.records()[i].gate, replay.distance()) << "scan " << i;
    replay.update(m.records()[i].prior, m.records()[i].pose);
  }
  EXPECT_DOUBLE_EQ(m.records()[1].gate, 2.0) << "the initial gate";
  EXPECT_NE(m.records().back().gate, 2.0) << "the gate follows the motion model's error";
  const TrajectoryError e = evaluate(est, truth);
  EXPECT_GT(e.length, 45);
  EXPECT_LT(e.end_translation, 0.01 * e.length) << "end-point error " << e.end_translation << " m over " << e.length << " m";
}
