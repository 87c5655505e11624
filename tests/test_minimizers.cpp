// Error minimizers: exact recovery, weights, degeneracy detection and remapping, parameters, speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "../src/minimizers/observable_solve.hpp"
#include "../src/minimizers/point_to_plane_system.hpp"
#include "robicp/minimizers/point_to_plane.hpp"
#include "robicp/minimizers/point_to_point.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

namespace robicp {
namespace {

using test::random_transform;

// Owns what a MatchedPairs views. `original` is the reading before any estimate is applied.
struct Scene {
  Matrix3Xf original, reading, reference, normals;
  std::vector<int> reading_ids, reference_ids;
  Eigen::ArrayXf weights;

  MatchedPairs pairs() const {
    return {reading, reference, normals.cols() ? &normals : nullptr, reading_ids, reference_ids, weights};
  }
  void apply(const Eigen::Isometry3d& T) {
    reading = (T.linear().cast<float>() * original).colwise() + T.translation().cast<float>();
  }
};

// Exact correspondences: reading point m is G applied to reference point m.
Scene exact_scene(const PointCloud& ref, const Eigen::Isometry3d& G) {
  Scene s;
  s.reference = ref.points;
  s.normals = ref.normals;
  s.original = (G.linear().cast<float>() * ref.points).colwise() + G.translation().cast<float>();
  s.reading = s.original;
  s.reading_ids.resize(static_cast<size_t>(ref.size()));
  std::iota(s.reading_ids.begin(), s.reading_ids.end(), 0);
  s.reference_ids = s.reading_ids;
  s.weights = Eigen::ArrayXf::Ones(ref.size());
  return s;
}

// Runs `iterations` ICP steps with fixed correspondences; returns the accumulated estimate.
Eigen::Isometry3d iterate(const ErrorMinimizer& m, Scene& s, int iterations, MinimizerResult* last = nullptr) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < iterations; ++i) {
    s.apply(T);
    const MinimizerResult r = m.solve(s.pairs());
    T = r.delta * T;
    if (last) *last = r;
  }
  return T;
}

// Replaces every 5th pair's reference by a far-away point (a gross outlier) with weight `w`.
void add_outliers(Scene& s, float w) {
  const Index n = s.reference.cols();
  s.reference.conservativeResize(3, 2 * n);
  s.normals.conservativeResize(3, s.normals.cols() ? 2 * n : 0);
  Rng rng(99);
  for (Index i = 0; i < n; ++i) {
    s.reference.col(n + i) = s.reference.col(i) + Eigen::Vector3f(3, -2, 1.5f) * static_cast<float>(rng.uniform());
    if (s.normals.cols()) s.normals.col(n + i) = Eigen::Vector3f(0.6f, 0.8f, 0);
  }
  for (size_t m = 0; m < s.reference_ids.size(); m += 5) {
    s.reference_ids[m] += static_cast<int>(n);
    s.weights[static_cast<Index>(m)] = w;
  }
}

PointCloud make_plane(int n) {
  Rng rng(5);
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform(-5, 5), y = rng.uniform(-5, 5);  // sequenced, unlike constructor arguments
    c.points.col(i) = Eigen::Vector3d(x, y, 0).cast<float>();
    c.normals.col(i) = Eigen::Vector3f::UnitZ();
  }
  return c;
}

// Two parallel walls x = +-1.5 and a floor z = 0, 40 m long in y: nothing constrains y.
PointCloud make_corridor(int n) {
  Rng rng(6);
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const float y = static_cast<float>(rng.uniform(-20, 20)), a = static_cast<float>(rng.uniform());
    const int face = i % 3;
    if (face < 2) {
      const float x = face == 0 ? -1.5f : 1.5f;
      c.points.col(i) = Eigen::Vector3f(x, y, 2.5f * a);
      c.normals.col(i) = Eigen::Vector3f(face == 0 ? 1.f : -1.f, 0, 0);
    } else {
      c.points.col(i) = Eigen::Vector3f(3 * a - 1.5f, y, 0);
      c.normals.col(i) = Eigen::Vector3f::UnitZ();
    }
  }
  return c;
}

Eigen::Isometry3d make_T(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

// ---------------------------------------------------------------- point-to-point

TEST(PointToPoint, RecoversRandomTransformInOneStep) {
  const PointToPointErrorMinimizer m(1e-3);
  const PointCloud room = test::make_room(3000, 1);
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Eigen::Isometry3d G = random_transform(seed, 1.0, 25);
    Scene s = exact_scene(room, G);
    const MinimizerResult r = m.solve(s.pairs());
    EXPECT_FALSE(r.degenerate) << r.degeneracy;
    EXPECT_LT(translation_error(r.delta, G.inverse()), 1e-5) << "seed " << seed;
    EXPECT_LT(rotation_error(r.delta, G.inverse()), 1e-5) << "seed " << seed;
  }
}

TEST(PointToPoint, ZeroWeightOutliersAreIgnoredAndUnitWeightOnesAreNot) {
  const PointToPointErrorMinimizer m(1e-3);
  const Eigen::Isometry3d G = random_transform(3, 1.0, 25);
  Scene s = exact_scene(test::make_room(3000, 2), G);
  add_outliers(s, 0.f);
  MinimizerResult r = m.solve(s.pairs());
  EXPECT_LT(translation_error(r.delta, G.inverse()), 1e-5);
  EXPECT_LT(rotation_error(r.delta, G.inverse()), 1e-5);
  s.weights.setOnes();
  r = m.solve(s.pairs());
  EXPECT_GT(translation_error(r.delta, G.inverse()), 0.1);
}

TEST(PointToPoint, ArbitraryPositiveWeightsKeepTheExactAnswer) {
  const PointToPointErrorMinimizer m(1e-3);
  const Eigen::Isometry3d G = random_transform(4, 1.0, 25);
  Scene s = exact_scene(test::make_room(2000, 3), G);
  Rng rng(1);
  for (Index i = 0; i < s.weights.size(); ++i) s.weights[i] = static_cast<float>(rng.uniform(0.01, 10));
  const MinimizerResult r = m.solve(s.pairs());
  EXPECT_LT(translation_error(r.delta, G.inverse()), 1e-5);
  EXPECT_LT(rotation_error(r.delta, G.inverse()), 1e-5);
}

TEST(PointToPoint, FarFromTheOriginStaysExact) {  // double accumulation and centred covariance
  const PointToPointErrorMinimizer m(1e-3);
  PointCloud room = test::make_room(2000, 4);
  room.points.colwise() += Eigen::Vector3f(3000, -2000, 100);
  const Eigen::Isometry3d G = make_T({1, 2, 3}, 0.2, {0.3, -0.1, 0.2});
  Scene s = exact_scene(room, G);
  const MinimizerResult r = m.solve(s.pairs());
  // Float coordinates of ~3.6 km are rounded to ~1.2e-4 m: the alignment is exact up to that rounding.
  double worst = 0;
  for (Index i = 0; i < room.size(); ++i)
    worst = std::max(worst, (r.delta * s.reading.col(i).cast<double>() - room.points.col(i).cast<double>()).norm());
  EXPECT_LT(worst, 5e-4);
  EXPECT_LT(rotation_error(r.delta, G.inverse()), 1e-5);
}

TEST(PointToPoint, CoplanarPointsAreExactNotReflected) {  // rank-2 covariance: the reflection fix decides
  const PointToPointErrorMinimizer m(1e-3);
  for (std::uint64_t seed = 20; seed < 28; ++seed) {
    const Eigen::Isometry3d G = random_transform(seed, 1.0, 25);
    Scene s = exact_scene(make_plane(500), G);
    const MinimizerResult r = m.solve(s.pairs());
    EXPECT_FALSE(r.degenerate) << r.degeneracy;
    EXPECT_GT(r.delta.linear().determinant(), 0.5);
    EXPECT_LT(translation_error(r.delta, G.inverse()), 1e-5);
    EXPECT_LT(rotation_error(r.delta, G.inverse()), 1e-5);
  }
}

TEST(PointToPoint, CollinearPointsAreFlaggedAndTheLineIsAligned) {
  const PointToPointErrorMinimizer m(1e-3);
  PointCloud line;
  line.points.resize(3, 50);
  for (int i = 0; i < 50; ++i) line.points.col(i) = static_cast<float>(i) * Eigen::Vector3f(0.1f, 0.05f, -0.02f);
  const Eigen::Isometry3d G = make_T({0, 0, 1}, 0.3, {0.5, 0.2, -0.1});
  Scene s = exact_scene(line, G);
  const MinimizerResult r = m.solve(s.pairs());
  EXPECT_TRUE(r.degenerate);
  EXPECT_NE(r.degeneracy.find("collinear"), std::string::npos) << r.degeneracy;
  EXPECT_NE(r.degeneracy.find("rotation about"), std::string::npos) << r.degeneracy;
  for (Index i = 0; i < line.size(); ++i)  // the best partial answer still maps the line onto itself
    EXPECT_LT((r.delta * s.reading.col(i).cast<double>() - line.points.col(i).cast<double>()).norm(), 1e-5);
}

TEST(PointToPoint, FewerThanThreePositiveWeightsIsDegenerate) {
  const PointToPointErrorMinimizer m(1e-3);
  Scene s = exact_scene(test::make_room(100, 5), random_transform(5, 1.0, 25));
  s.weights.setZero();
  s.weights[3] = s.weights[40] = 1;
  const MinimizerResult r = m.solve(s.pairs());
  EXPECT_TRUE(r.degenerate);
  EXPECT_NE(r.degeneracy.find("fewer than 3"), std::string::npos) << r.degeneracy;
}

TEST(PointToPoint, NoPositiveWeightGivesIdentity) {
  const PointToPointErrorMinimizer m(1e-3);
  Scene s = exact_scene(test::make_room(100, 5), random_transform(5, 1.0, 25));
  s.weights.setZero();
  const MinimizerResult r = m.solve(s.pairs());
  EXPECT_TRUE(r.degenerate);
  EXPECT_TRUE(r.delta.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(PointToPoint, IdenticalPointsGiveTranslationOnly) {
  const PointToPointErrorMinimizer m(1e-3);
  PointCloud one;
  one.points = Eigen::Vector3f(1, 2, 3).replicate(1, 10);
  Scene s = exact_scene(one, make_T({0, 0, 1}, 0.4, {0.1, 0.2, 0.3}));
  const MinimizerResult r = m.solve(s.pairs());
  EXPECT_TRUE(r.degenerate);
  EXPECT_NE(r.degeneracy.find("coincide"), std::string::npos) << r.degeneracy;
  EXPECT_TRUE(r.delta.linear().isIdentity());
  EXPECT_LT((r.delta * s.reading.col(0).cast<double>() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-6);
}

// ---------------------------------------------------------------- point-to-plane

TEST(PointToPlane, ConvergesToRandomTransformInAtMostTenSteps) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  const PointCloud room = test::make_room(5000, 7);
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Eigen::Isometry3d G = random_transform(seed, 1.0, 25);
    Scene s = exact_scene(room, G);
    int steps = 0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    while (steps < 10 && (translation_error(T, G.inverse()) > 1e-6 || rotation_error(T, G.inverse()) > 1e-6)) {
      s.apply(T);
      const MinimizerResult r = m.solve(s.pairs());
      EXPECT_FALSE(r.degenerate) << r.degeneracy;
      T = r.delta * T;
      ++steps;
    }
    EXPECT_LT(translation_error(T, G.inverse()), 1e-5) << "seed " << seed;
    EXPECT_LT(rotation_error(T, G.inverse()), 1e-5) << "seed " << seed;
    std::printf("seed %llu: %d point-to-plane steps\n", static_cast<unsigned long long>(seed), steps);
  }
}

TEST(PointToPlane, OneStepIsExactForATranslation) {  // the linearisation only approximates rotation
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  const Eigen::Isometry3d G = make_T({0, 0, 1}, 0, {0.7, -0.4, 0.25});
  Scene s = exact_scene(test::make_room(3000, 8), G);
  const MinimizerResult r = m.solve(s.pairs());
  EXPECT_LT(translation_error(r.delta, G.inverse()), 1e-6);
  EXPECT_LT(rotation_error(r.delta, G.inverse()), 1e-6);
}

TEST(PointToPlane, OneStepErrorIsSecondOrderInTheRotation) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  const PointCloud room = test::make_room(3000, 9);
  double previous = 0;
  for (const double angle : {0.02, 0.01}) {
    const Eigen::Isometry3d G = make_T({1, -2, 3}, angle, {0.05, 0.02, -0.03});
    Scene s = exact_scene(room, G);
    const double e = rotation_error(m.solve(s.pairs()).delta, G.inverse());
    EXPECT_LT(e, angle * angle);
    if (previous > 0) {
      EXPECT_LT(e, previous / 3);  // halving the angle divides the error by ~4
    }
    previous = e;
  }
}

TEST(PointToPlane, ZeroWeightOutliersAreIgnoredAndUnitWeightOnesAreNot) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  const Eigen::Isometry3d G = random_transform(11, 1.0, 25);
  Scene s = exact_scene(test::make_room(4000, 10), G);
  add_outliers(s, 0.f);
  Eigen::Isometry3d T = iterate(m, s, 10);
  EXPECT_LT(translation_error(T, G.inverse()), 1e-5);
  EXPECT_LT(rotation_error(T, G.inverse()), 1e-5);
  s.weights.setOnes();
  T = iterate(m, s, 10);
  EXPECT_GT(translation_error(T, G.inverse()), 0.01);  // 1000 x the error with weight 0
}

TEST(PointToPlane, NeedsReferenceNormals) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  EXPECT_TRUE(m.needs_reference_normals());
  PointCloud room = test::make_room(100, 1);
  room.normals.resize(3, 0);
  Scene s = exact_scene(room, Eigen::Isometry3d::Identity());
  try {
    m.solve(s.pairs());
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs reference normals"), std::string::npos) << e.what();
  }
}

TEST(PointToPlane, RejectsInconsistentPairs) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  Scene s = exact_scene(test::make_room(100, 1), Eigen::Isometry3d::Identity());
  s.reference_ids[7] = 100;
  EXPECT_THROW(m.solve(s.pairs()), Error);
  s.reference_ids[7] = 7;
  s.weights.conservativeResize(99);
  EXPECT_THROW(m.solve(s.pairs()), Error);
}

// The normal equations written the obvious way, as a reference for the vectorised kernels.
PointToPlaneSystem naive_system(const MatchedPairs& p) {
  PointToPlaneSystem sys;
  for (size_t m = 0; m < p.reading_ids.size(); ++m) {
    const Eigen::Vector3d x = p.reading.col(p.reading_ids[m]).cast<double>();
    const Eigen::Vector3d q = p.reference.col(p.reference_ids[m]).cast<double>();
    const Eigen::Vector3d n = p.reference_normals->col(p.reference_ids[m]).cast<double>();
    const double w = p.weights[static_cast<Index>(m)];
    Vector6d J;
    J << x.cross(n), n;
    sys.A += w * J * J.transpose();
    sys.b += w * J * n.dot(q - x);
    sys.weight_sum += w;
    sys.point_sum += w * x;
    sys.point_norm2_sum += w * x.squaredNorm();
    sys.positive += w > 0;
  }
  return sys;
}

TEST(PointToPlane, BothKernelsMatchTheNaiveSumsForAnyPairCount) {
  const PointCloud room = test::make_room(1200, 16);
  for (const int n : {0, 1, 2, 3, 4, 5, 6, 7, 9, 1001}) {
    Scene s = exact_scene(room, random_transform(16, 0.5, 10));
    s.reading_ids.resize(static_cast<size_t>(n));
    s.reference_ids.resize(static_cast<size_t>(n));
    s.weights = Eigen::ArrayXf::LinSpaced(n, 0.f, 2.f);  // includes a zero weight
    const PointToPlaneSystem ref = naive_system(s.pairs());
    for (const AccumulateKernel k : {AccumulateKernel::Auto, AccumulateKernel::Baseline}) {
      const PointToPlaneSystem sys = accumulate_point_to_plane(s.pairs(), false, k);
      const double scale = 1 + ref.A.norm();
      EXPECT_LT((sys.A - ref.A).norm(), 1e-12 * scale) << n;
      EXPECT_LT((sys.b - ref.b).norm(), 1e-12 * scale) << n;
      EXPECT_NEAR(sys.weight_sum, ref.weight_sum, 1e-9) << n;
      EXPECT_LT((sys.point_sum - ref.point_sum).norm(), 1e-9) << n;
      EXPECT_NEAR(sys.point_norm2_sum, ref.point_norm2_sum, 1e-9 * (1 + ref.point_norm2_sum)) << n;
      EXPECT_EQ(sys.positive, ref.positive) << n;
    }
  }
}

TEST(PointToPlane, WellConstrainedRoomIsNotDegenerate) {
  const PointCloud room = test::make_room(5000, 12);
  Scene s = exact_scene(room, random_transform(12, 0.5, 10));
  const PointToPlaneSystem sys = accumulate_point_to_plane(s.pairs(), false);
  const ObservableSolution o =
      solve_observable(sys.A, sys.b, sys.centroid(), sys.rms_radius(), FreeDofs::All, 1e-3);
  EXPECT_FALSE(o.degenerate) << o.degeneracy;
  EXPECT_GT(o.min_ratio, 1e-2);
  std::printf("room: smallest/largest eigenvalue ratio %.3g\n", o.min_ratio);
}

TEST(PointToPlane, SinglePlaneIsFlaggedAndDoesNotSlideAlongIt) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  // In-plane shift and yaw (unobservable) plus a lift and a tilt (observable).
  const Eigen::Isometry3d G = make_T({0.1, 0.1, 1}, 0.2, {0.3, -0.2, 0.1});
  Scene s = exact_scene(make_plane(2000), G);
  MinimizerResult r;
  const Eigen::Isometry3d T = iterate(m, s, 10, &r);
  EXPECT_TRUE(r.degenerate);
  std::printf("plane: %s\n", r.degeneracy.c_str());
  EXPECT_NE(r.degeneracy.find("translation along any direction normal to (0.00, 0.00, 1.00)"), std::string::npos)
      << r.degeneracy;
  EXPECT_NE(r.degeneracy.find("rotation about (0.00, 0.00, 1.00)"), std::string::npos) << r.degeneracy;
  // The reading ends on the plane z = 0, but its centroid has not moved along the plane nor turned about z.
  Eigen::Vector3d before = Eigen::Vector3d::Zero(), after = Eigen::Vector3d::Zero();
  double max_height = 0;
  for (Index i = 0; i < s.original.cols(); ++i) {
    const Eigen::Vector3d p = s.original.col(i).cast<double>(), q = T * p;
    before += p;
    after += q;
    max_height = std::max(max_height, std::fabs(q.z()));
  }
  EXPECT_LT(max_height, 1e-5);
  EXPECT_LT((after - before).head<2>().norm() / static_cast<double>(s.original.cols()), 1e-6);
  // No turn about the normal: T's rotation vector is horizontal (up to the second-order z of composing two
  // tilts), whereas recovering G's yaw would give a z component near 0.2.
  const Eigen::AngleAxisd aa(T.linear());
  EXPECT_LT(std::fabs(aa.angle() * aa.axis().z()), 1e-4);
}

TEST(PointToPlane, CorridorIsFlaggedAlongItsAxisAndOnlyThat) {
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  const Eigen::Isometry3d G = make_T({1, 2, 3}, 0.05, {0.1, 0.5, 0.05});
  Scene s = exact_scene(make_corridor(6000), G);
  const PointToPlaneSystem sys = accumulate_point_to_plane(s.pairs(), false);
  const ObservableSolution o =
      solve_observable(sys.A, sys.b, sys.centroid(), sys.rms_radius(), FreeDofs::All, 1e-3);
  ASSERT_EQ(o.lost_translations.size(), 1u) << o.degeneracy;
  EXPECT_TRUE(o.lost_rotations.empty()) << o.degeneracy;
  EXPECT_GT(std::fabs(o.lost_translations[0].y()), 1 - 1e-9);
  MinimizerResult r;
  const Eigen::Isometry3d T = iterate(m, s, 10, &r);
  EXPECT_TRUE(r.degenerate);
  std::printf("corridor: %s\n", r.degeneracy.c_str());
  EXPECT_NE(r.degeneracy.find("translation along (0.00, 1.00, 0.00) unobservable"), std::string::npos)
      << r.degeneracy;
  // Everything but y is recovered: T G differs from the identity by a pure translation along y.
  const Eigen::Isometry3d E = T * G;
  EXPECT_LT(rotation_error(E, Eigen::Isometry3d::Identity()), 1e-5);
  EXPECT_LT(std::hypot(E.translation().x(), E.translation().z()), 1e-5);
  EXPECT_GT(std::fabs(E.translation().y()), 0.1);  // the unobservable part was left alone, not guessed
}

TEST(PointToPlane, SphereLosesRotationAboutItsCentreOnly) {
  PointCloud sphere;
  const int n = 3000;
  sphere.points.resize(3, n);
  sphere.normals.resize(3, n);
  Rng rng(3);
  const Eigen::Vector3f c(4, -3, 2);
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(), y = rng.normal(), z = rng.normal();
    const Eigen::Vector3f d = Eigen::Vector3d(x, y, z).normalized().cast<float>();
    sphere.points.col(i) = c + 2.f * d;
    sphere.normals.col(i) = d;
  }
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  const Eigen::Vector3d shift(0.2, 0.1, -0.3);
  Scene s = exact_scene(sphere, make_T({0, 0, 1}, 0, shift));
  MinimizerResult r;
  const Eigen::Isometry3d T = iterate(m, s, 5, &r);
  EXPECT_TRUE(r.degenerate);
  EXPECT_NE(r.degeneracy.find("rotation (every direction) through (4.00, -3.00, 2.00)"), std::string::npos)
      << r.degeneracy;
  EXPECT_EQ(r.degeneracy.find("translation"), std::string::npos) << r.degeneracy;
  // The observable part, the sphere's centre, is exact; the spin about it is only the minimum-norm remainder.
  EXPECT_LT((T * (c.cast<double>() + shift) - c.cast<double>()).norm(), 1e-5);
  EXPECT_LT(rotation_error(T, Eigen::Isometry3d::Identity()), 0.01);
}

TEST(PointToPlane, Force2DSolvesOnlyXYYaw) {
  const PointToPlaneErrorMinimizer m(true, false, 1e-3);
  const Eigen::Isometry3d G = make_T({0, 0, 1}, 0.3, {0.4, -0.3, 0});
  Scene s = exact_scene(test::make_room(4000, 13), G);
  Eigen::Isometry3d T = iterate(m, s, 10);
  EXPECT_LT(translation_error(T, G.inverse()), 1e-5);
  EXPECT_LT(rotation_error(T, G.inverse()), 1e-5);
  s.original.row(2).array() += 0.5f;  // a z offset and a tilt must stay untouched
  s.original = Eigen::AngleAxisf(0.1f, Eigen::Vector3f::UnitX()).toRotationMatrix() * s.original;
  T = iterate(m, s, 3);
  EXPECT_LT(std::fabs(T.translation().z()), 1e-12);
  EXPECT_LT((T.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(PointToPlane, Force4DOFKeepsRollAndPitch) {
  const PointToPlaneErrorMinimizer m(false, true, 1e-3);
  const Eigen::Isometry3d G = make_T({0, 0, 1}, -0.25, {0.4, -0.3, 0.2});
  Scene s = exact_scene(test::make_room(4000, 14), G);
  Eigen::Isometry3d T = iterate(m, s, 10);
  EXPECT_LT(translation_error(T, G.inverse()), 1e-5);
  EXPECT_LT(rotation_error(T, G.inverse()), 1e-5);
  s.original = Eigen::AngleAxisf(0.1f, Eigen::Vector3f::UnitY()).toRotationMatrix() * s.original;
  T = iterate(m, s, 3);
  EXPECT_LT((T.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

// ---------------------------------------------------------------- registry

TEST(MinimizerRegistry, ModulesParametersAndRanges) {
  Registry<ErrorMinimizer> reg("error minimizer");
  register_error_minimizers(reg);
  EXPECT_EQ(reg.create("PointToPointErrorMinimizer")->name(), "PointToPointErrorMinimizer");
  EXPECT_TRUE(reg.create("PointToPlaneErrorMinimizer", {{"force2D", "1"}})->needs_reference_normals());
  for (const char* name : {"PointToPointErrorMinimizer", "PointToPlaneErrorMinimizer"}) {
    try {
      reg.create(name, {{"degeneracyThreshold", "1.5"}});
      FAIL() << "no exception";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("degeneracyThreshold"), std::string::npos) << e.what();
    }
  }
  try {
    reg.create("PointToPlaneErrorMinimizer", {{"force2D", "1"}, {"force4DOF", "1"}});
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("force4DOF"), std::string::npos) << e.what();
  }
  for (const auto& spec : reg.modules()) {
    EXPECT_FALSE(spec.doc.empty());
    for (const auto& p : spec.params) EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

}  // namespace
}  // namespace robicp
