// libpointmatcher's other error minimizers: Identity, PointToPointSimilarity (and the registration's scale),
// force2D / force4DOF, and the covariance of the *WithCov minimizers (Censi 2007).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>

#include "robicp/io/io.hpp"
#include "robicp/minimizers/identity.hpp"
#include "robicp/minimizers/point_to_plane_with_cov.hpp"
#include "robicp/minimizers/point_to_point_similarity.hpp"
#include "robicp/minimizers/point_to_point_with_cov.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

namespace robicp {
namespace {

using test::make_room;

// Owns what a MatchedPairs views: pair m is reading.col(m) with reference.col(m).
struct Pairs {
  Matrix3Xf reading, reference, normals;
  std::vector<int> ids;
  Eigen::ArrayXf weights;

  explicit Pairs(const PointCloud& ref) : reading(ref.points), reference(ref.points), normals(ref.normals) {
    ids.resize(static_cast<size_t>(ref.size()));
    std::iota(ids.begin(), ids.end(), 0);
    weights = Eigen::ArrayXf::Ones(ref.size());
  }
  MatchedPairs view() const { return {reading, reference, normals.cols() ? &normals : nullptr, ids, ids, weights}; }
};

// p -> T (s p)
Matrix3Xf similar(const Matrix3Xf& points, const Eigen::Isometry3d& T, double s) {
  return ((s * T.linear()).cast<float>() * points).colwise() + T.translation().cast<float>();
}

Eigen::Isometry3d make_T(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

Eigen::Matrix4d similarity_matrix(const Eigen::Isometry3d& T, double s) {
  Eigen::Matrix4d M = T.matrix();
  M.topLeftCorner<3, 3>() *= s;
  return M;
}

Pipeline pipeline(const std::string& minimizer, const std::string& reference_filters = "[]") {
  return parse_pipeline("referenceDataPointsFilters: " + reference_filters + R"(
matcher: {KDTreeMatcher: {knn: 1}}
outlierFilters: [NullOutlierFilter]
errorMinimizer: )" + minimizer + R"(
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 1.0e-9, minDiffTransErr: 1.0e-9, smoothLength: 2}
  - CounterTransformationChecker: {maxIterationCount: 300}
)",
                        "<test>");
}

// The covariance the loop asks for: of the step solve() gives on these pairs.
std::optional<Matrix6d> covariance_of(const ErrorMinimizer& m, const MatchedPairs& pairs) {
  return m.covariance(pairs, m.solve(pairs));
}

void expect_symmetric_psd(const Matrix6d& C) {
  EXPECT_EQ((C - C.transpose()).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(C);
  EXPECT_GE(es.eigenvalues()(0), -1e-12 * es.eigenvalues()(5)) << es.eigenvalues().transpose();
  EXPECT_GT(es.eigenvalues()(5), 0);
}

// ---------------------------------------------------------------- Identity

TEST(IdentityMinimizer, StepIsTheIdentityAndTheRegistrationStaysAtTheStart) {
  PointCloud room = make_room(3000, 1);
  Pairs pairs(room);
  pairs.reading = similar(room.points, make_T({1, 2, 3}, 0.3, {1, 0, 0}), 1);
  const MinimizerResult step = IdentityErrorMinimizer().solve(pairs.view());
  EXPECT_TRUE(step.delta.matrix().isIdentity(0));
  EXPECT_EQ(step.scale, 1.0);
  EXPECT_FALSE(IdentityErrorMinimizer().covariance(pairs.view(), step));

  const Icp icp(pipeline("IdentityErrorMinimizer"));
  const Eigen::Isometry3d start = make_T({0, 0, 1}, 0.1, {0.3, -0.2, 0.1});
  PointCloud far = room;
  far.points.colwise() += Eigen::Vector3f(50, 20, -5);  // the centring must not move it either
  const Result r = icp(room, far, start);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT((r.transform.matrix() - start.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.scale, 1.0);
}

// ---------------------------------------------------------------- similarity

TEST(SimilarityMinimizer, RecoversScaleRotationTranslationInOneStep) {
  PointCloud room = make_room(4000, 2);
  room.points.colwise() += Eigen::Vector3f(30, -10, 5);  // away from the origin: t depends on the scale
  Pairs pairs(room);
  const Eigen::Isometry3d G = make_T({1, -1, 2}, 0.4, {0.5, 2, -1});
  const double s = 1 / 1.3;
  pairs.reading = similar(room.points, G, s);  // reading = G (s q): the step must be its inverse
  const MinimizerResult r = PointToPointSimilarityErrorMinimizer(1e-3).solve(pairs.view());
  EXPECT_FALSE(r.degenerate) << r.degeneracy;
  EXPECT_NEAR(r.scale, 1.3, 1e-5);
  const Eigen::Matrix4d inverse = similarity_matrix(G, s).inverse();
  EXPECT_LT((similarity_matrix(r.delta, r.scale) - inverse).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SimilarityMinimizer, ZeroWeightOutliersAreIgnored) {
  PointCloud room = make_room(2000, 3);
  Pairs pairs(room);
  pairs.reading = similar(room.points, make_T({0, 0, 1}, 0.2, {0.1, 0, 0}), 0.8);
  for (Index m = 0; m < pairs.reading.cols(); m += 4) {
    pairs.reference.col(m) += Eigen::Vector3f(5, -3, 2);
    pairs.weights[m] = 0;
  }
  const MinimizerResult r = PointToPointSimilarityErrorMinimizer(1e-3).solve(pairs.view());
  EXPECT_NEAR(r.scale, 1 / 0.8, 1e-5);
}

TEST(SimilarityMinimizer, CoincidentReadingKeepsScaleOne) {
  PointCloud room = make_room(50, 4);
  Pairs pairs(room);
  pairs.reading.colwise() = Eigen::Vector3f(1, 2, 3);
  const MinimizerResult r = PointToPointSimilarityErrorMinimizer(1e-3).solve(pairs.view());
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.scale, 1.0);
}

TEST(SimilarityMinimizer, RigidMinimizersLeaveScaleExactlyOne) {
  PointCloud room = make_room(2000, 5);
  Pairs pairs(room);
  pairs.reading = similar(room.points, make_T({1, 0, 0}, 0.1, {0.1, 0.2, 0}), 1.2);
  const Registry<ErrorMinimizer> reg = [] {
    Registry<ErrorMinimizer> r("error minimizer");
    register_error_minimizers(r);
    return r;
  }();
  for (const char* name : {"PointToPointErrorMinimizer", "PointToPlaneErrorMinimizer", "IdentityErrorMinimizer",
                           "PointToPointWithCovErrorMinimizer", "PointToPlaneWithCovErrorMinimizer"})
    EXPECT_EQ(reg.create(name)->solve(pairs.view()).scale, 1.0) << name;
}

// A whole registration: the reading is the room at 1/1.3 of its size, turned and moved, and both clouds are far
// from the origin (the loop centres on the reference's centroid: the scale must be composed with that shift).
TEST(SimilarityIcp, RecoversScaleOnePointThreeAndTheFull4x4) {
  const PointCloud room = make_room(20000, 6);
  const double scale = 1.3;
  const Eigen::Matrix4d M = similarity_matrix(make_T({0.2, -0.3, 1}, 0.12, {0.3, -0.2, 0.15}), scale);
  const Eigen::Vector3d D(40, -25, 8), D_reading(-30, 12, 3);  // reference and reading offsets
  PointCloud reference = room, reading = room;
  reference.points.colwise() += D.cast<float>();
  const Eigen::Matrix4d to_reading = M.inverse();
  reading.points = ((to_reading.topLeftCorner<3, 3>().cast<float>() * room.points).colwise() +
                    (to_reading.topRightCorner<3, 1>() + D_reading).cast<float>());
  Eigen::Matrix4d truth = M;  // reading -> reference: D + M (p - D_reading)
  truth.topRightCorner<3, 1>() += D - M.topLeftCorner<3, 3>() * D_reading;
  const Eigen::Isometry3d start(Eigen::Translation3d(D - D_reading));  // rigid, scale 1
  const Result r = Icp(pipeline("PointToPointSimilarityErrorMinimizer"))(reading, reference, start);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.scale, scale, 1e-4);
  EXPECT_LT((r.matrix() - truth).cwiseAbs().maxCoeff(), 1e-3) << r.matrix() << "\n" << truth;
  // The rigid part and the scale reproduce the 4x4: p -> transform (scale p).
  const Eigen::Vector3d p(1, 2, 3);
  EXPECT_LT((r.transform * (r.scale * p) - (r.matrix() * p.homogeneous()).head<3>()).norm(), 1e-9);
  EXPECT_LT((r.transform.linear().transpose() * r.transform.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(SimilarityIcp, RigidRegistrationHasScaleOneAndItsMatrixIsTheTransform) {
  PointCloud reference = make_room(5000, 7);
  PointCloud reading = reference;
  reading.transform(make_T({0, 0, 1}, 0.05, {0.1, 0, 0}));
  const Result r = Icp(pipeline("PointToPointErrorMinimizer"))(reading, reference);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.scale, 1.0);
  EXPECT_TRUE(r.matrix() == r.transform.matrix());
  EXPECT_FALSE(r.covariance);
}

// ---------------------------------------------------------------- force4DOF / force2D

TEST(Force4DOF, RecoversYawAndTranslationThroughTheRegistration) {
  const PointCloud reference = make_room(20000, 8);
  const Eigen::Isometry3d truth = make_T({0, 0, 1}, 0.15, {0.25, -0.2, 0.1});
  PointCloud reading = reference;
  reading.transform(truth.inverse());
  const Result r = Icp(pipeline("{PointToPlaneErrorMinimizer: {force4DOF: 1}}"))(reading, reference);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(translation_error(r.transform, truth), 1e-4);
  EXPECT_LT(rotation_error(r.transform, truth), 1e-5);
}

TEST(Force4DOF, IgnoresRollAndPitch) {
  const PointCloud reference = make_room(20000, 9);
  const Eigen::Isometry3d yaw = make_T({0, 0, 1}, -0.1, {0.2, 0.1, -0.1});
  const Eigen::Isometry3d tilt = make_T({1, 1, 0}, 0.03, {0, 0, 0});
  PointCloud reading = reference;
  reading.transform((yaw * tilt).inverse());
  const Eigen::Isometry3d start = make_T({0, 1, 0}, 0.02, {0, 0, 0});  // a prior pitch: must be kept
  const Result r = Icp(pipeline("{PointToPlaneErrorMinimizer: {force4DOF: 1}}"))(reading, reference, start);
  ASSERT_TRUE(r.ok()) << r.message;
  const Eigen::Matrix3d steps = r.transform.linear() * start.linear().transpose();        // what the loop added
  EXPECT_LT((steps * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-9);  // pure yaw
  EXPECT_LT(std::fabs(Eigen::AngleAxisd(steps).angle() - 0.1), 0.02);
}

TEST(Force2D, RecoversXYYawAndNeverMovesZ) {
  const PointCloud reference = make_room(20000, 10);
  const Eigen::Isometry3d truth = make_T({0, 0, 1}, 0.2, {0.3, -0.25, 0});
  PointCloud reading = reference;
  reading.transform(truth.inverse());
  reading.points.row(2).array() += 0.2f;  // z is not solved: stays off by 0.2 m
  const Result r = Icp(pipeline("{PointToPlaneErrorMinimizer: {force2D: 1}}"))(reading, reference);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(rotation_error(r.transform, truth), 1e-3);  // the z offset biases the pairs a little
  EXPECT_LT((r.transform.translation() - truth.translation()).head<2>().norm(), 1e-3);
  EXPECT_LT(std::fabs(r.transform.translation().z()), 1e-9);
  EXPECT_LT((r.transform.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

// ---------------------------------------------------------------- covariance (Censi 2007)

// Six points at +-a on the axes, exact pairs: rotation variance 0 (ranges along the lines of sight do not turn
// them), translation = mean(q) - mean(p) with two reading and two reference points per axis:
// var t_k = 4 sigma^2 / 36 = sigma^2 / 9, no correlation.
TEST(Covariance, PointToPointMatchesItsClosedFormOnSixAxisPoints) {
  PointCloud c;
  c.points.resize(3, 6);
  const float a = 2;
  c.points << a, -a, 0, 0, 0, 0, 0, 0, a, -a, 0, 0, 0, 0, 0, 0, a, -a;
  const Pairs pairs(c);
  const double sigma = 0.05;
  const std::optional<Matrix6d> C = covariance_of(PointToPointWithCovErrorMinimizer(1e-3, sigma), pairs.view());
  ASSERT_TRUE(C);
  Matrix6d expected = Matrix6d::Zero();
  expected.diagonal().tail<3>().setConstant(sigma * sigma / 9);
  EXPECT_LT((*C - expected).cwiseAbs().maxCoeff(), 1e-15) << *C;
}

// Empirical covariance of the step over noisy draws of the ranges of both clouds (Censi's noise model).
Matrix6d monte_carlo(const ErrorMinimizer& m, const PointCloud& room, double sigma, int trials) {
  Pairs pairs(room);
  Rng rng(77);
  Matrix6d sum = Matrix6d::Zero();
  for (int k = 0; k < trials; ++k) {
    for (Index i = 0; i < room.size(); ++i) {
      const Eigen::Vector3f p = room.points.col(i), d = p.normalized();
      pairs.reading.col(i) = p + static_cast<float>(sigma * rng.normal()) * d;
      pairs.reference.col(i) = p + static_cast<float>(sigma * rng.normal()) * d;
    }
    const MinimizerResult r = m.solve(pairs.view());
    const Eigen::AngleAxisd aa(r.delta.linear());
    Eigen::Matrix<double, 6, 1> x;
    x << aa.angle() * aa.axis(), r.delta.translation();
    sum += x * x.transpose();
  }
  return sum / trials;
}

// The predicted covariance at the exact pairs against the spread of the estimates from noisy ranges.
void expect_matches_monte_carlo(const ErrorMinimizer& m, const PointCloud& room, double sigma) {
  const Pairs exact(room);
  const std::optional<Matrix6d> C = covariance_of(m, exact.view());
  ASSERT_TRUE(C) << m.name();
  expect_symmetric_psd(*C);
  const Matrix6d empirical = monte_carlo(m, room, sigma, 400);
  for (int k = 0; k < 6; ++k)  // 400 draws: a variance is within about 3 x 7 % of its true value
    EXPECT_NEAR(empirical(k, k) / (*C)(k, k), 1.0, 0.25) << m.name() << " DoF " << k;
  EXPECT_NEAR(empirical.trace() / C->trace(), 1.0, 0.15) << m.name();
}

TEST(Covariance, PointToPlaneMatchesTheSpreadOfNoisyEstimates) {
  PointCloud room = make_room(1500, 11);
  room.points.colwise() += Eigen::Vector3f(1, 2, 0.5);  // the ranges' origin off the room's centre
  expect_matches_monte_carlo(PointToPlaneWithCovErrorMinimizer(false, false, 1e-3, 0.02), room, 0.02);
}

TEST(Covariance, PointToPointMatchesTheSpreadOfNoisyEstimates) {
  PointCloud room = make_room(1500, 12);
  room.points.colwise() += Eigen::Vector3f(1, 2, 0.5);
  expect_matches_monte_carlo(PointToPointWithCovErrorMinimizer(1e-3, 0.02), room, 0.02);
}

TEST(Covariance, ShrinksWithMorePairsAndLessNoise) {
  for (const bool plane : {true, false}) {
    auto cov = [plane](int n, double sigma) {
      const Pairs pairs(make_room(n, 13));
      const std::optional<Matrix6d> C =
          plane ? covariance_of(PointToPlaneWithCovErrorMinimizer(false, false, 1e-3, sigma), pairs.view())
                : covariance_of(PointToPointWithCovErrorMinimizer(1e-3, sigma), pairs.view());
      EXPECT_TRUE(C);
      expect_symmetric_psd(*C);
      return *C;
    };
    const Matrix6d few = cov(500, 0.01), many = cov(5000, 0.01), quiet = cov(500, 0.005);
    EXPECT_LT(many.trace(), 0.2 * few.trace()) << plane;  // about 1/10 for 10x the pairs
    EXPECT_LT((quiet - 0.25 * few).cwiseAbs().maxCoeff(), 1e-12 * few.cwiseAbs().maxCoeff()) << plane;  // sigma^2
  }
}

TEST(Covariance, Force4DOFHasNoRollOrPitchVarianceAndADegenerateSceneHasNone) {
  const Pairs pairs(make_room(2000, 14));
  const std::optional<Matrix6d> C =
      covariance_of(PointToPlaneWithCovErrorMinimizer(false, true, 1e-3, 0.01), pairs.view());
  ASSERT_TRUE(C);
  EXPECT_EQ(C->topRows<2>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(C->leftCols<2>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((C->bottomRightCorner<4, 4>().determinant()), 0);

  PointCloud plane = make_room(500, 15);
  plane.points.row(2).setZero();
  plane.normals.colwise() = Eigen::Vector3f::UnitZ();  // sliding along the floor is unobservable
  EXPECT_FALSE(covariance_of(PointToPlaneWithCovErrorMinimizer(false, false, 1e-3, 0.01), Pairs(plane).view()));
}

// The registration's covariance is in the reference frame: moving both clouds by D conjugates the answer
// (rotation about the new origin: t gains D x omega).
TEST(Covariance, RegistrationReportsItInTheReferenceFrame) {
  const PointCloud room = make_room(8000, 16);
  PointCloud reading = room;
  reading.transform(make_T({0, 0, 1}, 0.05, {0.1, 0, 0}));
  const Icp icp(pipeline("PointToPlaneWithCovErrorMinimizer"));
  const Result near = icp(reading, room);
  const Eigen::Vector3f D(60, -40, 10);
  PointCloud far_reading = reading, far_room = room;
  far_reading.points.colwise() += D;
  far_room.points.colwise() += D;
  const Result far = icp(far_reading, far_room);
  ASSERT_TRUE(near.covariance && far.covariance);
  Matrix6d A = Matrix6d::Identity();
  A.block<3, 3>(3, 0) << 0, -D.z(), D.y(), D.z(), 0, -D.x(), -D.y(), D.x(), 0;
  const Matrix6d expected = A * *near.covariance * A.transpose();
  EXPECT_LT((*far.covariance - expected).cwiseAbs().maxCoeff(), 1e-3 * expected.cwiseAbs().maxCoeff());
  expect_symmetric_psd(*far.covariance);
}

// ---------------------------------------------------------------- robicp register

// `robicp ARGS`: exit status and everything it printed.
std::pair<int, std::string> robicp_cli(const std::string& args) {
  const std::string log = test::fresh_path("cli.txt");
  const int rc = std::system((std::string(ROBICP_CLI) + " " + args + " > " + log + " 2>&1").c_str());
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  return {rc, text.str()};
}

std::string write_config(const std::string& name, const std::string& minimizer) {
  const std::string path = test::fresh_path(name);
  std::ofstream(path) << "matcher: {KDTreeMatcher: {knn: 1}}\nerrorMinimizer: " << minimizer
                      << "\ntransformationCheckers:\n  - CounterTransformationChecker: {maxIterationCount: 200}\n"
                         "  - DifferentialTransformationChecker: {minDiffRotErr: 1.0e-9, minDiffTransErr: 1.0e-9}\n";
  return path;
}

TEST(RegisterCommand, PrintsAndWritesTheFull4x4AndTheScale) {
  PointCloud reference = make_room(8000, 17), reading = reference;
  const Eigen::Matrix4d truth = similarity_matrix(make_T({0, 0, 1}, 0.05, {0.1, -0.1, 0.05}), 1.3);
  const Eigen::Matrix4d to_reading = truth.inverse();
  reading.points = (to_reading.topLeftCorner<3, 3>().cast<float>() * reference.points).colwise() +
                   to_reading.topRightCorner<3, 1>().cast<float>();
  const std::string ref = test::fresh_path("ref.xyz"), rd = test::fresh_path("rd.xyz"), out = test::fresh_path("T.txt");
  write_cloud(ref, reference);
  write_cloud(rd, reading);
  const auto [rc, text] = robicp_cli("register -c " + write_config("sim.yaml", "PointToPointSimilarityErrorMinimizer") +
                                     " -r " + ref + " -p " + rd + " -o " + out);
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("scale: 1.3"), std::string::npos) << text;
  std::ifstream in(out);
  Eigen::Matrix4d written;
  for (int k = 0; k < 16; ++k) in >> written(k / 4, k % 4);
  EXPECT_LT((written - truth).cwiseAbs().maxCoeff(), 1e-3) << written;

  const auto [rc2, text2] = robicp_cli("register -c " + write_config("cov.yaml", "PointToPointWithCovErrorMinimizer") +
                                       " -r " + ref + " -p " + ref);
  ASSERT_EQ(rc2, 0) << text2;
  EXPECT_NE(text2.find("covariance (rx ry rz [rad], tx ty tz [m]"), std::string::npos) << text2;
  EXPECT_EQ(text2.find("scale:"), std::string::npos) << text2;  // rigid: no scale line
}

// ---------------------------------------------------------------- registry

TEST(LpmMinimizerRegistry, NamesParametersAndRanges) {
  Registry<ErrorMinimizer> reg("error minimizer");
  register_error_minimizers(reg);
  for (const char* name : {"IdentityErrorMinimizer", "PointToPointSimilarityErrorMinimizer",
                           "PointToPointWithCovErrorMinimizer", "PointToPlaneWithCovErrorMinimizer"})
    EXPECT_EQ(reg.create(name)->name(), name);
  EXPECT_TRUE(reg.find("IdentityErrorMinimizer")->params.empty());
  for (const char* name : {"PointToPointWithCovErrorMinimizer", "PointToPlaneWithCovErrorMinimizer"}) {
    const ModuleSpec* spec = reg.find(name);
    const auto p = std::find_if(spec->params.begin(), spec->params.end(),
                                [](const ParamSpec& x) { return x.name == "sensorStdDev"; });
    ASSERT_NE(p, spec->params.end()) << name;
    EXPECT_EQ(std::stod(p->default_value), 0.01);
    EXPECT_THROW(reg.create(name, {{"sensorStdDev", "-0.1"}}), ConfigError);
  }
  EXPECT_TRUE(reg.create("PointToPlaneWithCovErrorMinimizer")->needs_reference_normals());
  EXPECT_THROW(reg.create("PointToPlaneWithCovErrorMinimizer", {{"force2D", "1"}, {"force4DOF", "1"}}), ConfigError);
}

}  // namespace
}  // namespace robicp
