// Mapping: the moving-window map stays bounded, trajectories round-trip through TUM files and are scored as
// KITTI does, and scan-to-map ICP along the simulated indoor-outdoor route drifts by less than 1 %.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "robicp/datasets/kitti_sequence.hpp"
#include "robicp/datasets/perturbation.hpp"
#include "robicp/datasets/pose_files.hpp"
#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/mapping/defaults.hpp"
#include "robicp/mapping/mapper.hpp"
#include "robicp/mapping/trajectory.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using namespace robicp::mapping;

namespace {
// n points with normals, uniform in a cube of side `side` at `centre`.
PointCloud blob(int n, const Eigen::Vector3f& centre, float side, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < 3; ++r) c.points(r, i) = centre[r] + side * static_cast<float>(rng.uniform(-0.5, 0.5));
    c.normals.col(i) = Eigen::Vector3f::UnitZ();
  }
  return c;
}

Eigen::Isometry3d at(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}
}  // namespace

TEST(LocalMap, WindowKeepsTheLastScansAndTheMapBounded) {
  WindowOptions o;
  o.scans = 5;
  o.max_density = 1e9;  // no decimation here
  LocalMap map(o);
  for (int i = 0; i < 50; ++i) {
    map.add(blob(1000, Eigen::Vector3f(float(i), 0, 0), 1.f, static_cast<std::uint64_t>(i)), at(i, 0));
    EXPECT_LE(map.scans(), 5);
    EXPECT_EQ(map.size(), 1000 * map.scans());
  }
  const PointCloud c = map.cloud();
  EXPECT_GT(c.points.row(0).minCoeff(), 44.4f) << "only scans 45-49 remain";
  EXPECT_TRUE(c.has_normals());

  WindowOptions by_distance;
  by_distance.scans = 0;
  by_distance.distance = 10;
  by_distance.max_density = 1e9;
  LocalMap far(by_distance);
  for (int i = 0; i < 30; ++i) far.add(blob(100, Eigen::Vector3f(2.f * i, 0, 0), 1.f, 1), at(2 * i, 0));
  EXPECT_EQ(far.scans(), 6) << "poses within 10 m of the newest: 0, 2, ..., 10 m behind";
}

TEST(LocalMap, DensityCapHoldsWhereScansOverlap) {
  WindowOptions o;
  o.scans = 0;
  o.max_density = 1000;
  o.cell = 0.2;  // at most 8 points per cell
  LocalMap map(o);
  for (int i = 0; i < 20; ++i) map.add(blob(5000, Eigen::Vector3f::Zero(), 1.f, static_cast<std::uint64_t>(i)), at(0, 0));
  // A 1 m cube spans at most 6^3 cells of 0.2 m.
  EXPECT_LE(map.size(), 8 * 216);
  EXPECT_GE(map.size(), 8 * 125 * 9 / 10) << "the cells fill up";
  EXPECT_THROW(map.add(PointCloud{blob(10, Eigen::Vector3f::Zero(), 1.f, 3).points}, at(0, 0)), Error) << "no normals";
}

TEST(Trajectory, TumRoundTrip) {
  std::vector<study::PoseEntry> poses;
  for (int i = 0; i < 20; ++i)
    poses.push_back({"", 0.1 * i + 1e9, test::random_transform(static_cast<std::uint64_t>(i), 50.0, 180.0)});
  const std::string path = test::temp_dir() + "/t.tum";
  study::write_tum_poses(path, poses);
  const auto back = study::read_tum_poses(path);
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_DOUBLE_EQ(back[i].timestamp, poses[i].timestamp);
    EXPECT_LT((back[i].pose.matrix() - poses[i].pose.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Trajectory, EndPointAndRelativeErrorsOfKnownDrifts) {
  std::vector<Eigen::Isometry3d> ref, est;
  for (int i = 0; i <= 100; ++i) {
    ref.push_back(at(i, 0));     // 100 m straight
    est.push_back(at(1.01 * i, 0));  // 1 % too long
  }
  const TrajectoryError e = evaluate(est, ref, 10);
  EXPECT_NEAR(e.length, 100, 1e-9);
  EXPECT_NEAR(e.end_translation, 1.0, 1e-9);
  EXPECT_NEAR(e.rpe_translation_percent, 1.0, 1e-9);
  EXPECT_NEAR(e.rpe_rotation_deg_per_m, 0, 1e-12);
  EXPECT_EQ(e.segments, 91);
  // A constant offset of the whole estimate is aligned away by the first pose.
  std::vector<Eigen::Isometry3d> moved;
  for (const auto& T : ref) moved.push_back(at(5, 7) * T);
  EXPECT_NEAR(evaluate(moved, ref).end_translation, 0, 1e-9);
  EXPECT_THROW(evaluate({ref[0]}, {ref[0]}), Error);
}

TEST(Mapper, ConstantVelocityPriorStaysRigid) {
  Mapper m(default_mapping_pipeline(), MapperOptions{});
  // Priors compound the last pose every scan: rounding must not grow into a non-rotation.
  const PointCloud scan = blob(2000, Eigen::Vector3f(3, 0, 0), 2.f, 1);
  Eigen::Isometry3d pose = test::random_transform(4, 1.0, 30.0);
  for (int i = 0; i < 60; ++i) {
    const ScanRecord& r = m.add(scan, i < 2 ? pose : m.predict());
    EXPECT_NEAR(r.pose.linear().determinant(), 1.0, 1e-12) << "scan " << i;
  }
}

// The paper's mapping test in small: the first 100 scans (48 m) of the simulated indoor-outdoor route, along the
// corridor, out through the door and into the park, with the default pipeline (Cauchy MAD).
TEST(Mapper, IndoorOutdoorRouteDriftsLessThanOnePercent) {
  const auto route = study::make_route_dataset(1);
  Mapper m(default_mapping_pipeline(), MapperOptions{});
  std::vector<Eigen::Isometry3d> est, truth;
  for (int i = 0; i < 100; ++i) {
    const ScanRecord& r = m.add(route->scan(i), i == 0 ? route->pose(0) : m.predict());
    EXPECT_NE(r.status, "failed") << "scan " << i << ": " << r.message;
    EXPECT_NE(r.status, "rejected") << "scan " << i << ": " << r.message;
    est.push_back(r.pose);
    truth.push_back(route->pose(i));
    EXPECT_LE(m.map().scans(), 20) << "the window";
  }
  const TrajectoryError e = evaluate(est, truth);
  EXPECT_GT(e.length, 45);
  EXPECT_LT(e.end_translation, 0.01 * e.length) << "end-point error " << e.end_translation << " m over " << e.length << " m";
}

// The map searched by its voxels instead of a kd-tree: the same matches (exact kNN both) but for the order of equal
// distances, whose rounding differences (1e-8 m) ICP amplifies a little from scan to scan.
TEST(Mapper, VoxelSearchFollowsTheKdTreesRoute) {
  const auto route = study::make_route_dataset(1);
  MapperOptions voxels;
  voxels.search = MapSearch::Voxels;
  Mapper a(default_mapping_pipeline(), MapperOptions{}), b(default_mapping_pipeline(), voxels);
  for (int i = 0; i < 40; ++i) {
    const ScanRecord& ra = a.add(route->scan(i), i == 0 ? route->pose(0) : a.predict());
    const ScanRecord& rb = b.add(route->scan(i), i == 0 ? route->pose(0) : b.predict());
    EXPECT_EQ(rb.status, ra.status) << "scan " << i;
    EXPECT_LT((rb.pose.translation() - ra.pose.translation()).norm(), 1e-3) << "scan " << i;
    EXPECT_LE(std::abs(rb.map_points - ra.map_points), 20) << "scan " << i << ": the maps differ by a few points at most";
  }
}

TEST(KittiSequence, PosesAreCameraPosesTimesTheCalibration) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(test::temp_dir()) / "kitti_seq";
  fs::remove_all(dir);
  fs::create_directories(dir / "velodyne");
  for (int i = 0; i < 2; ++i) {
    PointCloud c = blob(10, Eigen::Vector3f::Zero(), 1.f, static_cast<std::uint64_t>(i));
    c.normals.resize(3, 0);
    c.set_descriptor("intensity", Eigen::MatrixXf::Ones(1, 10));
    write_cloud((dir / "velodyne" / ("00000" + std::to_string(i) + ".bin")).string(), c);
  }
  std::ofstream(dir / "calib.txt") << "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: 0 -1 0 0.5 0 0 -1 0.1 1 0 0 -0.2\n";
  std::ofstream(dir / "poses.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 2\n";
  const study::KittiSequence seq(dir.string());
  ASSERT_EQ(seq.size(), 2);
  EXPECT_EQ(seq.scan(1).size(), 10);
  Eigen::Matrix4d tr;
  tr << 0, -1, 0, 0.5, 0, 0, -1, 0.1, 1, 0, 0, -0.2, 0, 0, 0, 1;
  Eigen::Matrix4d p1 = Eigen::Matrix4d::Identity();
  p1(2, 3) = 2;
  EXPECT_LT((seq.pose(1).matrix() - p1 * tr).cwiseAbs().maxCoeff(), 1e-12);

  std::ofstream(dir / "calib.txt") << "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n";
  try {
    study::KittiSequence bad(dir.string());
    ADD_FAILURE() << "no error without Tr";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("calib.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Tr:"), std::string::npos) << e.what();
  }
}

// The odometry prior: the last registered pose moved by the odometry's own motion; with an odometry that drifts
// (5 % scale error, 0.5 deg of yaw per scan), mapping still follows the route.
TEST(Mapper, OdometryPriorCorrectsADriftingOdometry) {
  const auto route = study::make_route_dataset(1);
  Mapper m(default_mapping_pipeline(), MapperOptions{});
  EXPECT_TRUE(m.predict(at(1, 0), at(3, 1)).isApprox(at(3, 1))) << "no scan yet: the odometry pose itself";
  std::vector<Eigen::Isometry3d> odometry = {route->pose(0)}, est, truth;
  for (int i = 1; i < 40; ++i) {
    Eigen::Isometry3d motion = route->pose(i - 1).inverse() * route->pose(i);
    motion.translation() *= 1.05;
    motion.linear() = motion.linear() * Eigen::AngleAxisd(0.5 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    odometry.push_back(odometry.back() * motion);
  }
  for (int i = 0; i < 40; ++i) {
    const Eigen::Isometry3d prior = i == 0 ? odometry[0] : m.predict(odometry[static_cast<size_t>(i - 1)], odometry[static_cast<size_t>(i)]);
    if (i > 0) {
      const Eigen::Isometry3d expected = m.records().back().pose * (odometry[static_cast<size_t>(i - 1)].inverse() * odometry[static_cast<size_t>(i)]);
      EXPECT_LT((prior.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    }
    est.push_back(m.add(route->scan(i), prior).pose);
    truth.push_back(route->pose(i));
  }
  const TrajectoryError e = evaluate(est, truth), raw = evaluate(odometry, truth);
  EXPECT_GT(raw.end_translation, 0.5) << "the odometry alone drifts";
  EXPECT_LT(e.end_translation, 0.01 * e.length) << "end-point error " << e.end_translation << " m over " << e.length << " m";
}
