// The simulator: exact ray intersections, the grid, the lidar's noise, range and occlusion, and the
// simulated datasets (determinism, size, overlap along the walk).
#include <gtest/gtest.h>

#include <cmath>

#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"
#include "robicp/matching/kdtree.hpp"

namespace robicp::study::sim {
namespace {

constexpr double kEps = 1e-9;
const double kSqrt2 = std::sqrt(2.0);

Ray ray(const Vec3& origin, const Vec3& dir) { return Ray{origin, dir.normalized()}; }
double hit(const Primitive& p, const Ray& r) { return p.intersect(r, 1e9).value_or(-1); }

// ---- Primitives against closed forms ----

TEST(SimPrimitives, PlaneHitAtKnownDistance) {
  const Plane floor(Vec3::UnitZ(), -2);  // z = -2
  EXPECT_NEAR(hit(floor, ray({0, 0, 0}, {1, 0, -1})), 2 * kSqrt2, kEps);
  EXPECT_FALSE(floor.intersect(ray({0, 0, 0}, {1, 0, 1}), 1e9));  // going away
  EXPECT_FALSE(floor.intersect(ray({0, 0, 0}, {0, 0, -1}), 1.5));  // beyond t_max
  EXPECT_NEAR(floor.distance({3, 4, 1}), 3, kEps);
}

TEST(SimPrimitives, AxisAlignedBoxHitsNearFaceAndExitsFromInside) {
  const Box box = Box::from_corners({1, -1, -1}, {3, 1, 1});
  EXPECT_NEAR(hit(box, ray({0, 0, 0}, {1, 0, 0})), 1, kEps);
  EXPECT_NEAR(hit(box, ray({2, 0, 0}, {1, 0, 0})), 1, kEps);  // from inside: the far face
  EXPECT_FALSE(box.intersect(ray({0, 0, 0}, {0, 1, 0}), 1e9));
  EXPECT_NEAR(box.distance({0, 0, 0}), 1, kEps);
  EXPECT_NEAR(box.distance({2, 0.5, 0}), 0.5, kEps);  // inside: to the nearest face
  EXPECT_TRUE(box.normal({1, 0, 0}).isApprox(Vec3(-1, 0, 0)));
}

TEST(SimPrimitives, RotatedBoxHitsItsLeadingEdge) {
  // A unit cube turned 45 degrees about z presents an edge at distance sqrt(2) from its centre.
  const Box box(Vec3(5, 0, 0), Vec3::Ones(), Eigen::AngleAxisd(std::atan(1.0), Vec3::UnitZ()).toRotationMatrix());
  EXPECT_NEAR(hit(box, ray({0, 0, 0}, {1, 0, 0})), 5 - kSqrt2, kEps);
  EXPECT_NEAR(hit(box, ray({0, 0.5, 0}, {1, 0, 0})), 5 - kSqrt2 + 0.5, kEps);  // 45-degree face
}

TEST(SimPrimitives, VerticalCylinderSideAndCap) {
  const Frustum trunk = Frustum::cylinder({4, 0, -1}, {4, 0, 1}, 0.5);
  EXPECT_NEAR(hit(trunk, ray({0, 0, 0}, {1, 0, 0})), 3.5, kEps);
  EXPECT_NEAR(hit(trunk, ray({0, 0.3, 0}, {1, 0, 0})), 4 - std::sqrt(0.25 - 0.09), kEps);  // chord
  EXPECT_NEAR(hit(trunk, ray({4, 0, 5}, {0, 0, -1})), 4, kEps);                           // top cap
  EXPECT_FALSE(trunk.intersect(ray({0, 0, 2}, {1, 0, 0}), 1e9));                           // above it
  EXPECT_NEAR(trunk.distance({0, 0, 0}), 3.5, kEps);
  EXPECT_NEAR(trunk.distance({4, 0, 3}), 2, kEps);
}

TEST(SimPrimitives, TiltedCylinderCutsAnEllipse) {
  // Axis at 45 degrees in the x-z plane: the ray along x meets a section r / sin(45) = r sqrt(2) wide.
  const Frustum branch = Frustum::cylinder({2, 0, -3}, {8, 0, 3}, 1);
  EXPECT_NEAR(hit(branch, ray({0, 0, 0}, {1, 0, 0})), 5 - kSqrt2, kEps);
  // Perpendicular to the ray, the axis is at distance 5: the hit is at 5 - r.
  const Frustum across = Frustum::cylinder({5, -3, -3}, {5, 3, 3}, 1);
  EXPECT_NEAR(hit(across, ray({0, 0, 0}, {1, 0, 0})), 4, kEps);
}

TEST(SimPrimitives, ConeRadiusShrinksLinearly) {
  const Frustum cone({3, 0, 0}, Vec3::UnitZ(), 2, 1, 0);  // radius 0.5 at z = 1
  EXPECT_NEAR(hit(cone, ray({0, 0, 1}, {1, 0, 0})), 2.5, kEps);
  EXPECT_FALSE(cone.intersect(ray({0, 0, 2.5}, {1, 0, 0}), 1e9));  // above the apex, not the mirror nappe
  EXPECT_NEAR(hit(cone, ray({3, 0, -4}, {0, 0, 1})), 4, kEps);      // base cap
}

TEST(SimPrimitives, SphereFromOutsideAndInside) {
  const Sphere s(Vec3(0, 0, 5), 1);
  EXPECT_NEAR(hit(s, ray({0, 0, 0}, {0, 0, 1})), 4, kEps);
  EXPECT_NEAR(hit(s, ray({0, 0, 5}, {1, 0, 0})), 1, kEps);
  EXPECT_NEAR(s.distance({0, 0, 0}), 4, kEps);
}

HeightField wavy_ground() {
  return HeightField(Eigen::AlignedBox2d(Eigen::Vector2d(-50, -50), Eigen::Vector2d(50, 50)), 0.2,
                     {{0.5, 1.0, 0.0, 0.0}}, {{10, 0, 1.5, 2}});
}

TEST(SimPrimitives, HeightFieldVerticalRaysHitTheAnalyticHeight) {
  const HeightField g = wavy_ground();
  for (double x : {-7.3, -1.0, 0.4, 2.9, 10.0}) {
    const double h = 0.2 + 0.5 * std::sin(x) + 1.5 * std::exp(-0.5 * ((x - 10) * (x - 10) + 9) / 4);
    EXPECT_NEAR(hit(g, ray({x, 3, 10}, {0, 0, -1})), 10 - h, 1e-6) << "x = " << x;
  }
}

TEST(SimPrimitives, HeightFieldGrazingRaysStopAtTheFirstCrossing) {
  const HeightField g = wavy_ground();
  for (double slope : {0.03, 0.1, 0.3}) {
    const Ray r = ray({-20, 1, 1.5}, {1, 0.2, -slope});
    const double t = hit(g, r);
    ASSERT_GT(t, 0) << "slope " << slope;
    EXPECT_LT(g.distance(r.at(t)), 1e-6);
    for (double s = 0; s < t - 1e-3; s += 0.005) ASSERT_GT(r.at(s).z(), g.height(r.at(s).x(), r.at(s).y()));
  }
  EXPECT_FALSE(g.intersect(ray({0, 0, 5}, {1, 0, 0.1}), 1e9));  // above everything, rising
}

// ---- Scene ----

TEST(SimScene, GridCastEqualsBruteForce) {
  const World w = make_forest(3, 5);
  Rng rng(11);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 o = w.path[static_cast<size_t>(i % 5)].translation();
    const Vec3 d{rng.normal(), rng.normal(), rng.normal()};  // braces: drawn in order
    const Ray r = ray(o, d);
    double best = 30;
    int id = -1;
    for (int k = 0; k < w.scene.size(); ++k)
      if (auto t = w.scene.primitive(k).intersect(r, best)) best = *t, id = k;
    const auto h = w.scene.cast(r, 30);
    ASSERT_EQ(h.has_value(), id >= 0) << "ray " << i;
    if (h) {
      EXPECT_NEAR(h->t, best, 1e-9) << "ray " << i;
    }
  }
}

TEST(SimScene, CastBeforeBuildThrows) {
  Scene s;
  s.emplace<Sphere>(Vec3::Zero(), 1.0);
  EXPECT_THROW(s.cast(ray({5, 0, 0}, {-1, 0, 0}), 10), Error);
  s.build();
  EXPECT_NEAR(s.cast(ray({5, 0, 0}, {-1, 0, 0}), 10)->t, 4, kEps);
}

// ---- Lidar ----

TEST(SimLidar, RangeNoiseIsGaussianWithTheConfiguredSigmaClippedAt4Sigma) {
  Scene s;  // the scanner at the centre of a 10 m sphere: every true range is 10
  s.emplace<Sphere>(Vec3::Zero(), 10.0);
  s.build();
  LidarOptions o;
  o.range_noise = 0.01;
  const PointCloud c = scan(s, Eigen::Isometry3d::Identity(), o, 5);
  ASSERT_EQ(c.size(), static_cast<Index>(o.beams) * o.azimuth_steps);
  double sum = 0, sum2 = 0, worst = 0;
  for (Index i = 0; i < c.size(); ++i) {
    const double e = c.points.col(i).cast<double>().norm() - 10;
    sum += e, sum2 += e * e, worst = std::max(worst, std::abs(e));
  }
  const double n = static_cast<double>(c.size());
  EXPECT_NEAR(sum / n, 0, 3e-4);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 5e-4);
  EXPECT_LE(worst, 0.04 + 1e-5);
}

TEST(SimLidar, OccludedPointsAreNeverReturned) {
  Scene s;  // a wall at x in [5, 5.2] across everything ahead, another at x in [10, 10.2]
  s.add(std::make_unique<Box>(Box::from_corners({5, -100, -100}, {5.2, 100, 100})));
  s.add(std::make_unique<Box>(Box::from_corners({10, -100, -100}, {10.2, 100, 100})));
  s.build();
  LidarOptions o;
  o.max_range = 200;
  const PointCloud c = scan(s, Eigen::Isometry3d::Identity(), o, 1);
  int on_wall = 0;
  for (Index i = 0; i < c.size(); ++i) {
    ASSERT_LT(c.points(0, i), 5 + 4 * o.range_noise + 1e-4);
    on_wall += c.points(0, i) > 4.9;
  }
  EXPECT_GT(on_wall, 1000);
}

TEST(SimLidar, NoPointOutsideTheRangeLimits) {
  const SimulatedDataset ds(Environment::Structured, 2, {});
  LidarOptions o = ds.options().lidar;
  o.max_range = 8;
  o.min_range = 1.5;
  for (const auto& opts : {ds.options().lidar, o}) {
    const PointCloud c = scan(ds.scene(), ds.pose(3), opts, 9);
    ASSERT_GT(c.size(), 1000);
    for (Index i = 0; i < c.size(); ++i) {
      const float r = c.points.col(i).norm();
      ASSERT_LE(r, opts.max_range + 1e-4);
      ASSERT_GE(r, opts.min_range - 1e-4);
    }
  }
}

TEST(SimLidar, DropoutsLoseThatFractionOfReturns) {
  Scene s;
  s.emplace<Sphere>(Vec3::Zero(), 10.0);
  s.build();
  LidarOptions o;
  o.dropout = 0.25;
  const Index returns = scan(s, Eigen::Isometry3d::Identity(), o, 3).size();
  const double kept = static_cast<double>(returns) / (o.beams * o.azimuth_steps);
  EXPECT_NEAR(kept, 0.75, 0.01);
}

TEST(SimLidar, ExactNormalsAreUnitAndFaceTheScanner) {
  const SimulatedDataset ds(Environment::SemiStructured, 4, SimOptions::small());
  LidarOptions o = ds.options().lidar;
  o.normals = true;
  const PointCloud c = scan(ds.scene(), ds.pose(0), o, 1);
  ASSERT_TRUE(c.has_normals());
  for (Index i = 0; i < c.size(); ++i) {
    ASSERT_NEAR(c.normals.col(i).norm(), 1, 1e-5);
    ASSERT_LE(c.normals.col(i).dot(c.points.col(i)), 1e-6);
  }
}

TEST(SimLidar, BadOptionsThrow) {
  LidarOptions o;
  o.beams = 0;
  EXPECT_THROW(validate(o), Error);
  o = {};
  o.min_range = 40;
  EXPECT_THROW(validate(o), Error);
  o = {};
  o.dropout = 1;
  EXPECT_THROW(validate(o), Error);
}

// ---- Simulated datasets ----

// Ground-truth overlap: a point counts when the scanner would see it (range, field of view, occlusion).
TEST(SimLidar, VisibleFractionHonoursRangeFieldOfViewAndOcclusion) {
  Scene scene;
  scene.emplace<Plane>(Vec3::UnitX(), 10.0);                                      // a wall at x = 10
  scene.emplace<Box>(Vec3(5, 5, 0), Vec3(0.5, 0.5, 2));                           // a pillar at (5, 5)
  scene.build();
  LidarOptions o;  // -60..75 deg, 0.3..30 m
  const Eigen::Isometry3d at_origin = Eigen::Isometry3d::Identity();
  Matrix3Xf on_wall(3, 3);
  on_wall << 10, 10, 10, -2, 0, 2, 0, 1, -1;
  EXPECT_DOUBLE_EQ(visible_fraction(scene, at_origin, o, on_wall), 1.0);
  Matrix3Xf behind_pillar(3, 1);  // on the wall, straight behind the pillar seen from the origin
  behind_pillar << 10, 10, 0;
  EXPECT_DOUBLE_EQ(visible_fraction(scene, at_origin, o, behind_pillar), 0.0);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Vec3(-25, 0, 0);  // 35 m from the wall: beyond max_range
  EXPECT_DOUBLE_EQ(visible_fraction(scene, far, o, on_wall), 0.0);
  Matrix3Xf overhead(3, 1);  // straight up: above the 75 deg top ring
  overhead << 0.5, 0, 8;
  EXPECT_DOUBLE_EQ(visible_fraction(scene, at_origin, o, overhead), 0.0);
  Matrix3Xf mixed(3, 4);  // every 2nd point (stride 2): the first and third, one hidden
  mixed << 10, 0, 10, 0, 0, 0, 10, 0, 0, 0, 0, 0;
  EXPECT_DOUBLE_EQ(visible_fraction(scene, at_origin, o, mixed, 2), 0.5);
}

const Environment kEnvironments[] = {Environment::Structured, Environment::SemiStructured, Environment::Unstructured};

bool same(const PointCloud& a, const PointCloud& b) { return a.size() == b.size() && a.points == b.points; }

TEST(SimDataset, NamesSizesAndErrors) {
  const auto ds = make_simulated_dataset(Environment::SemiStructured, 1, SimOptions::small());
  EXPECT_EQ(ds->name(), "sim-semi-structured");
  EXPECT_EQ(ds->environment(), Environment::SemiStructured);
  EXPECT_EQ(ds->size(), SimOptions::small().scans);
  EXPECT_THROW(ds->scan(ds->size()), Error);
  EXPECT_THROW(ds->pose(-1), Error);
  EXPECT_THROW(make_simulated_dataset(Environment::Unknown, 1), Error);
  SimOptions none;
  none.scans = 0;
  EXPECT_THROW(make_simulated_dataset(Environment::Structured, 1, none), Error);
}

TEST(SimDataset, ScansAreDeterministicPerSeedAndDifferAcrossSeeds) {
  for (Environment env : kEnvironments) {
    const SimOptions small = SimOptions::small();
    const SimulatedDataset a(env, 7, small), b(env, 7, small), c(env, 8, small);
    EXPECT_TRUE(same(a.scan(2), b.scan(2))) << to_string(env);
    EXPECT_TRUE(same(a.scan(2), a.scan(2))) << to_string(env);
    EXPECT_TRUE(a.pose(2).isApprox(b.pose(2))) << to_string(env);
    EXPECT_FALSE(same(a.scan(2), c.scan(2))) << to_string(env);
    EXPECT_FALSE(same(a.scan(2), a.scan(3))) << to_string(env);
  }
}

TEST(SimDataset, EveryPointLiesOnASurfaceWithin4Sigma) {
  for (Environment env : kEnvironments) {
    const SimulatedDataset ds(env, 5, SimOptions::small());
    for (int i : {0, ds.size() - 1}) {
      PointCloud c = ds.scan(i);
      c.transform(ds.pose(i));
      for (Index k = 0; k < c.size(); ++k)
        ASSERT_LE(ds.scene().distance(c.points.col(k).cast<double>()), 4 * ds.options().lidar.range_noise + 1e-4)
            << to_string(env) << " scan " << i << " point " << k;
    }
  }
}

TEST(SimDataset, NothingLiesBetweenTheScannerAndAReturn) {
  for (Environment env : kEnvironments) {
    const SimulatedDataset ds(env, 6, SimOptions::small());
    const Eigen::Isometry3d pose = ds.pose(1);
    const PointCloud c = ds.scan(1);
    for (Index k = 0; k < c.size(); ++k) {
      const Vec3 p = c.points.col(k).cast<double>();
      const Ray r{pose.translation(), pose.linear() * p.normalized()};
      const double clear = p.norm() - 4 * ds.options().lidar.range_noise - 1e-4;  // the return's own surface excluded
      for (int j = 0; j < ds.scene().size(); ++j)
        ASSERT_FALSE(ds.scene().primitive(j).intersect(r, clear)) << to_string(env) << " point " << k;
    }
  }
}

TEST(SimDataset, EveryPoseStandsClearOfTheScene) {
  for (Environment env : kEnvironments)
    for (std::uint64_t seed : {1, 2}) {
      const SimulatedDataset ds(env, seed);
      for (int i = 0; i < ds.size(); ++i)
        EXPECT_GT(ds.scene().distance(ds.pose(i).translation()), 0.5) << to_string(env) << " pose " << i;
    }
}

TEST(SimDataset, DefaultScansHoldTensOfThousandsOfPoints) {
  for (Environment env : kEnvironments) {
    const SimulatedDataset ds(env, 1);
    EXPECT_EQ(ds.size(), 35);
    for (int i : {0, 17, 34}) {
      const Index n = ds.scan(i).size();
      EXPECT_GE(n, 20000) << to_string(env) << " scan " << i;
      EXPECT_LE(n, 60000) << to_string(env) << " scan " << i;
    }
  }
}

// Fraction of `reading` points (world frame) within 0.2 m of `reference`.
double overlap(const PointCloud& reference, const PointCloud& reading) {
  const KdTree tree(reference.points);
  int near = 0;
  for (Index i = 0; i < reading.size(); ++i) {
    int id;
    float d2;
    near += tree.knn(reading.points.col(i).data(), 1, &id, &d2, 0.04f);
  }
  return static_cast<double>(near) / static_cast<double>(reading.size());
}

TEST(SimDataset, ConsecutiveScansOverlapAndOverlapFallsAlongTheWalk) {
  for (Environment env : kEnvironments) {
    const SimulatedDataset ds(env, 1);
    auto world = [&](int i) {
      PointCloud c = ds.scan(i);
      c.transform(ds.pose(i));
      return c;
    };
    const PointCloud s0 = world(0), s1 = world(1), s4 = world(4), s12 = world(12);
    const double o1 = overlap(s0, s1), o4 = overlap(s0, s4), o12 = overlap(s0, s12);
    EXPECT_GT(o1, 0.7) << to_string(env);
    EXPECT_GT(o1, o4) << to_string(env);
    EXPECT_GT(o4, o12) << to_string(env);
    EXPECT_LT(o12, 0.4) << to_string(env);  // the walk goes far enough for low-overlap pairs
  }
}

// The simulator's overlap matrix is its ground truth: 1 on the diagonal, high for neighbours on the walk,
// falling with distance, and enough spread for the study's 40-100 % pairs.
TEST(SimDataset, OverlapMatrixIsVisibilityAndFallsAlongTheWalk) {
  for (Environment env : kEnvironments) {
    SimOptions o = SimOptions::small();
    o.scans = 16;
    const SimulatedDataset ds(env, 1, o);
    const Eigen::MatrixXd& m = ds.overlap_matrix();
    ASSERT_EQ(m.rows(), 16);
    EXPECT_TRUE(m.diagonal().isOnes()) << to_string(env);
    EXPECT_GE(m.minCoeff(), 0.0);
    EXPECT_LE(m.maxCoeff(), 1.0);
    EXPECT_GT(m(0, 1), 0.8) << to_string(env);
    EXPECT_GT(m(0, 1), m(0, 8)) << to_string(env);
    int in_range = 0;
    for (int r = 0; r < 16; ++r)
      for (int c = 0; c < 16; ++c) in_range += r != c && m(r, c) >= 0.4 && m(r, c) <= 0.6;
    EXPECT_GT(in_range, 0) << to_string(env) << ": no pair near 50 % overlap";
    EXPECT_TRUE(m.isApprox(SimulatedDataset(env, 1, o).overlap_matrix())) << "deterministic";
  }
}


// ---- Driven sequences ----

double polyline_length(const std::vector<Eigen::Vector2d>& w) {
  double length = 0;
  for (size_t i = 0; i + 1 < w.size(); ++i) length += (w[i + 1] - w[i]).norm();
  return length;
}

TEST(SimDrive, RoundedCornersAndFigureEightHaveTheirClosedFormLengths) {
  // A 10 m square from mid-side with 2 m arcs: 40 m less 8 r of cut sides plus a full circle of arcs.
  const std::vector<Eigen::Vector2d> square = {{0, -5}, {5, -5}, {5, 5}, {-5, 5}, {-5, -5}, {0, -5}};
  const auto rounded = round_corners(square, 2, 0.01);
  EXPECT_NEAR(polyline_length(rounded), 40 - 8 * 2 + 2 * M_PI * 2, 1e-3);
  for (const auto& p : rounded) EXPECT_LE(p.cwiseAbs().maxCoeff(), 5 + 1e-9);
  const auto eight = figure_eight({1, 2}, 14, 3, 0.01);
  EXPECT_NEAR(polyline_length(eight), 3 * 2 * M_PI * 14, 1e-2);
  EXPECT_LT((eight.back() - Eigen::Vector2d(1, 2)).norm(), 1e-9);
  EXPECT_NEAR(eight[eight.size() / 6].y(), 2 + 28, 0.1);  // half-way round the first circle: its top, north
  EXPECT_NEAR(eight[eight.size() / 2].y(), 2 - 28, 0.1);  // and of the second: its bottom, south
}

TEST(SimDrive, DrivesAreClosedSmoothLongAndClearOfTheScene) {
  for (Environment env : kEnvironments) {
    const auto ds = make_drive_dataset(env, 1, SimOptions::small());
    EXPECT_EQ(ds->name(), std::string("sim-") + to_string(env) + "-drive");
    double length = 0;
    for (int i = 1; i < ds->size(); ++i) {
      const Eigen::Isometry3d step = ds->pose(i - 1).inverse() * ds->pose(i);
      const double horizontal = (ds->pose(i).translation() - ds->pose(i - 1).translation()).head<2>().norm();
      EXPECT_NEAR(horizontal, 0.5, 0.02) << to_string(env) << " pose " << i;
      EXPECT_LT(Eigen::AngleAxisd(step.linear()).angle(), 0.4) << to_string(env) << " pose " << i;  // turns, no jumps
      EXPECT_GT(ds->scene().distance(ds->pose(i).translation()), 0.5) << to_string(env) << " pose " << i;
      length += horizontal;
    }
    EXPECT_GT(length, 250) << to_string(env);
    EXPECT_LT(length, 400) << to_string(env);
    EXPECT_LT((ds->pose(0).translation() - ds->pose(ds->size() - 1).translation()).norm(), 0.2) << to_string(env);
  }
  EXPECT_THROW(make_drive_dataset(Environment::Unknown, 1), Error);
}

}  // namespace
}  // namespace robicp::study::sim

