// The KITTI odometry devkit's metric (mapping/trajectory.hpp) and the KITTI folder export. The metric on straight trajectories with known drifts, against
// closed forms: a segment of L m starting at pose i ends at the first pose past L m, so on poses 1 m apart it
// spans L + 1 m, and there are ceil((D - L) / step) starts on a D m trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "robicp/datasets/kitti_sequence.hpp"
#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"
#include "robicp/mapping/export.hpp"
#include "robicp/mapping/trajectory.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using namespace robicp::mapping;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Poses 1 m apart along x, `metres` + 1 of them, yaw `yaw_per_m` rad per metre travelled, x scaled by `scale`.
std::vector<Eigen::Isometry3d> straight(int metres, double scale = 1, double yaw_per_m = 0) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= metres; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw_per_m * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(scale * i, 0, 0);
    poses.push_back(T);
  }
  return poses;
}

int starts(int metres, int length, int step) { return (metres - length + step - 1) / step; }

int closed_form_segments(int metres, int step) {
  int n = 0;
  for (int length = 100; length <= 800; length += 100) n += std::max(0, starts(metres, length, step));
  return n;
}

// The mean over the segments of (L + 1) / L: each segment's error grows with the 1 m it overshoots.
double mean_overshoot(int metres, int step) {
  double sum = 0;
  for (int length = 100; length <= 800; length += 100)
    sum += std::max(0, starts(metres, length, step)) * (length + 1.0) / length;
  return sum / closed_form_segments(metres, step);
}
}  // namespace

TEST(KittiMetric, TranslationScaledByOnePercentGivesOnePercent) {
  const KittiError e = evaluate_kitti(straight(1000, 1.01), straight(1000));
  EXPECT_EQ(e.segments, 440);  // 90 + 80 + ... + 20
  EXPECT_NEAR(e.translation_percent, 1.0 * mean_overshoot(1000, 10), 1e-9);
  EXPECT_GT(e.translation_percent, 1.0);
  EXPECT_LT(e.translation_percent, 1.01);
  EXPECT_NEAR(e.rotation_deg_per_m, 0, 1e-12);
}

TEST(KittiMetric, ConstantYawRateDriftGivesItsDegreesPerMetre) {
  const double deg_per_m = 0.02;
  const KittiError e = evaluate_kitti(straight(1000, 1, deg_per_m * kPi / 180), straight(1000));
  EXPECT_NEAR(e.rotation_deg_per_m, deg_per_m * mean_overshoot(1000, 10), 1e-9);
  EXPECT_EQ(e.segments, 440);
}

TEST(KittiMetric, SegmentCountIsTheClosedForm) {
  for (int metres : {150, 799, 800, 801, 1000, 1234})
    for (int step : {1, 7, 10})
      EXPECT_EQ(evaluate_kitti(straight(metres), straight(metres), step).segments, closed_form_segments(metres, step))
          << metres << " m, step " << step;
}

TEST(KittiMetric, ShorterThanTheFirstSegmentHasNone) {
  const KittiError e = evaluate_kitti(straight(99, 1.05), straight(99));
  EXPECT_EQ(e.segments, 0);
  EXPECT_EQ(e.translation_percent, 0);
  EXPECT_EQ(evaluate_kitti(straight(100), straight(100)).segments, 0);  // 100 m is not past 100 m
}

TEST(KittiMetric, RelativeMotionsOnlyAndFilledInByEvaluate) {
  const auto ref = straight(600), est = straight(600, 1.02, 0.001);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(5, -7, 2);
  std::vector<Eigen::Isometry3d> moved;
  for (const auto& T : est) moved.push_back(offset * T);
  const KittiError a = evaluate_kitti(est, ref), b = evaluate_kitti(moved, ref), c = evaluate(moved, ref).kitti;
  EXPECT_NEAR(a.translation_percent, b.translation_percent, 1e-9);
  EXPECT_NEAR(a.rotation_deg_per_m, b.rotation_deg_per_m, 1e-9);
  EXPECT_EQ(a.segments, c.segments);
  EXPECT_NEAR(a.translation_percent, c.translation_percent, 1e-9);
  EXPECT_THROW(evaluate_kitti(est, straight(599)), Error);
  EXPECT_THROW(evaluate_kitti(est, ref, 0), Error);
}

TEST(KittiExport, ReadsBackAsTheSameScansAndPosesRelativeToTheFirst) {
  const auto sim = study::make_drive_dataset(study::Environment::SemiStructured, 1, study::SimOptions::small());
  const std::string dir = test::temp_dir() + "/kitti_export";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(write_kitti_folder(*sim, dir, 3), 3);
  const study::KittiSequence back(dir);
  ASSERT_EQ(back.size(), 3);
  for (int i = 0; i < 3; ++i) {
    const PointCloud a = sim->scan(i), b = back.scan(i);
    ASSERT_EQ(a.size(), b.size()) << "scan " << i;
    EXPECT_EQ((a.points - b.points).cwiseAbs().maxCoeff(), 0.f) << "scan " << i;  // float32 both ways
    EXPECT_EQ(b.descriptor("intensity").cwiseAbs().maxCoeff(), 0.f);              // none in the simulator
    const Eigen::Isometry3d relative = sim->pose(0).inverse() * sim->pose(i);
    EXPECT_LT((back.pose(i).matrix() - relative.matrix()).cwiseAbs().maxCoeff(), 1e-12) << "pose " << i;
  }
  EXPECT_TRUE(back.pose(0).isApprox(Eigen::Isometry3d::Identity(), 1e-15));
}
