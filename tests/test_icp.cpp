// The whole pipeline: robust filters recover a transform that L2 cannot; real scans converge to one answer.
#include <gtest/gtest.h>

#include <cctype>

#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using namespace robicp::test;

namespace {
// Point-to-plane ICP on clouds that already carry normals, with one outlier filter.
Pipeline synthetic_pipeline(const std::string& outlier_filter, int max_iterations = 100) {
  return parse_pipeline(R"(
matcher: {KDTreeMatcher: {knn: 1}}
outlierFilters:
  - )" + outlier_filter + R"(
errorMinimizer: PointToPlaneErrorMinimizer
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 0.00001, minDiffTransErr: 0.00001, smoothLength: 2}
  - CounterTransformationChecker: {maxIterationCount: )" + std::to_string(max_iterations) + R"(}
)",
                        "<test>");
}

struct OutlierPair {
  PointCloud reference, reading;
  Eigen::Isometry3d truth;  // reading -> reference
};

// Reading = 70 % points of the room seen from another pose + 30 % gross outliers (clutter that the
// reference does not have: a crowd of random boxes' worth of points floating in the room).
OutlierPair make_outlier_pair(std::uint64_t seed) {
  OutlierPair p;
  p.reference = make_room(20000, seed);
  const PointCloud inliers = make_room(7000, seed + 1);
  Rng rng(seed + 2);
  const int n_out = 3000;
  PointCloud reading;
  reading.points.resize(3, inliers.size() + n_out);
  reading.points.leftCols(inliers.size()) = inliers.points;
  for (int i = 0; i < n_out; ++i)  // a clutter blob in one corner: biases L2 consistently
    reading.points.col(inliers.size() + i) =
        Eigen::Vector3f(static_cast<float>(rng.uniform(1.0, 3.5)), static_cast<float>(rng.uniform(-2.5, 0)),
                        static_cast<float>(rng.uniform(0.3, 2.5)));
  p.truth = random_transform(seed + 3, 0.3, 8.0);
  reading.transform(p.truth.inverse());  // so that truth maps reading onto reference
  p.reading = reading;
  return p;
}

double align_error_m(const std::string& filter, const OutlierPair& p, double* rot = nullptr) {
  const Icp icp(synthetic_pipeline(filter));
  const Result r = icp(p.reading, p.reference, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(r.ok()) << filter << ": " << r.message;
  if (rot) *rot = rotation_error(p.truth, r.transform);
  return translation_error(p.truth, r.transform);
}
}  // namespace

TEST(Icp, L2IsBiasedByGrossOutliers) {
  const OutlierPair p = make_outlier_pair(11);
  EXPECT_GT(align_error_m("NullOutlierFilter", p), 0.05);
}

class RobustFilter : public ::testing::TestWithParam<const char*> {};

TEST_P(RobustFilter, RecoversTransformDespite30PercentOutliers) {
  const OutlierPair p = make_outlier_pair(11);
  double rot = 0;
  const double t = align_error_m(GetParam(), p, &rot);
  EXPECT_LT(t, 0.01) << GetParam();
  EXPECT_LT(rot, 0.2 * M_PI / 180) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(
    PaperFilters, RobustFilter,
    ::testing::Values("RobustOutlierFilter: {robustFct: L1}",
                      "RobustOutlierFilter: {robustFct: huber, tuning: 0.2, scaleEstimator: mad}",
                      "RobustOutlierFilter: {robustFct: cauchy, tuning: 0.1, scaleEstimator: none}",
                      "RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}",
                      "RobustOutlierFilter: {robustFct: cauchy, tuning: 0.01, scaleEstimator: berg}",
                      "RobustOutlierFilter: {robustFct: sc, tuning: 1.0, scaleEstimator: mad}",
                      "RobustOutlierFilter: {robustFct: gm, tuning: 4.5, scaleEstimator: mad}",
                      "RobustOutlierFilter: {robustFct: welsch, tuning: 2.0, scaleEstimator: mad}",
                      "RobustOutlierFilter: {robustFct: tukey, tuning: 3.0, scaleEstimator: mad}",
                      "RobustOutlierFilter: {robustFct: student, tuning: 0.1, scaleEstimator: none}",
                      "MaxDistOutlierFilter: {maxDist: 0.3}",
                      "TrimmedDistOutlierFilter: {ratio: 0.6}",
                      "VarTrimmedDistOutlierFilter: {minRatio: 0.4, maxRatio: 1.0, lambda: 2.0}"),
    [](const ::testing::TestParamInfo<const char*>& info) {  // "RobustOutlierFilter_cauchy_0_8_mad"
      std::string name;
      for (const char* c = info.param; *c; ++c) {
        if (std::isalnum(static_cast<unsigned char>(*c))) name += *c;
        else if (!name.empty() && name.back() != '_') name += '_';
      }
      for (const char* drop : {"robustFct_", "tuning_", "scaleEstimator_", "DistOutlierFilter", "OutlierFilter"})
        for (size_t at; (at = name.find(drop)) != std::string::npos;) name.erase(at, std::string(drop).size());
      while (!name.empty() && name.back() == '_') name.pop_back();
      return name;
    });

TEST(Icp, ResultReportsStagesAndIterations) {
  const OutlierPair p = make_outlier_pair(5);
  const Icp icp(synthetic_pipeline("RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}"));
  const Result r = icp(p.reading, p.reference);
  EXPECT_EQ(r.status, Status::Converged);
  EXPECT_GT(r.iterations, 1);
  EXPECT_LE(r.iterations, 100);
  EXPECT_GT(r.times.matching, 0);
  EXPECT_GE(r.times.total, r.times.matching + r.times.minimization);
  EXPECT_GT(r.inlier_ratio, 0.5);
}

// coarseToFine runs exactly as scaleDistance point2point up to the first convergence, then goes on with the
// residuals' scale, within the same iteration cap; at the cap it stops as the coarse run did.
TEST(Icp, CoarseToFineScaleRefinesAfterTheFirstConvergence) {
  const OutlierPair p = make_outlier_pair(7);
  const std::string filter = "RobustOutlierFilter: {robustFct: gm, tuning: 4.52, distanceType: point2plane, scaleDistance: ";
  const Result coarse = Icp(synthetic_pipeline(filter + "point2point}"))(p.reading, p.reference);
  ASSERT_EQ(coarse.status, Status::Converged) << coarse.message;
  EXPECT_EQ(coarse.refined_at, 0);

  const Result fine = Icp(synthetic_pipeline(filter + "coarseToFine}"))(p.reading, p.reference);
  ASSERT_EQ(fine.status, Status::Converged) << fine.message;
  EXPECT_EQ(fine.refined_at, coarse.iterations);
  EXPECT_GT(fine.iterations, coarse.iterations + 1);  // the convergence test started over (smoothLength 2)
  EXPECT_LT(translation_error(p.truth, fine.transform), 0.01);
  EXPECT_LT(rotation_error(p.truth, fine.transform), 0.002);

  const Result capped = Icp(synthetic_pipeline(filter + "coarseToFine}", coarse.iterations))(p.reading, p.reference);
  EXPECT_EQ(capped.iterations, coarse.iterations);
  EXPECT_EQ(capped.refined_at, 0);
  EXPECT_TRUE(capped.transform.matrix() == coarse.transform.matrix());
  const Result one_more = Icp(synthetic_pipeline(filter + "coarseToFine}", coarse.iterations + 1))(p.reading, p.reference);
  EXPECT_EQ(one_more.iterations, coarse.iterations + 1);
  EXPECT_EQ(one_more.status, Status::MaxIterations);
}

// Counts the restarts the loop asks for, with the iteration each came after.
class RestartRecorder : public TransformationChecker {
 public:
  explicit RestartRecorder(std::vector<int>& after) : after_(after) {}
  std::string name() const override { return "RestartRecorder"; }
  CheckStatus check(const Eigen::Isometry3d&, const Eigen::Isometry3d&, CheckerState&) const override {
    return CheckStatus::Continue;
  }
  void restart(CheckerState& s) const override { after_.push_back(s.iteration); }

 private:
  std::vector<int>& after_;
};

// When coarse-to-fine filters switch, every checker is restarted through its own interface, once.
TEST(Icp, RefiningRestartsEveryCheckerOnce) {
  const OutlierPair p = make_outlier_pair(7);
  Pipeline pipeline = synthetic_pipeline(
      "RobustOutlierFilter: {robustFct: gm, tuning: 4.52, distanceType: point2plane, scaleDistance: coarseToFine}");
  std::vector<int> after;
  pipeline.checkers.push_back(std::make_shared<RestartRecorder>(after));
  const Result r = Icp(pipeline)(p.reading, p.reference);
  ASSERT_GT(r.refined_at, 0) << r.message;
  EXPECT_EQ(after, std::vector<int>{r.refined_at});
}

// Records what the loop tells the checkers of each iteration's matches.
class MatchRecorder : public TransformationChecker {
 public:
  explicit MatchRecorder(std::vector<Eigen::Vector2d>& seen) : seen_(seen) {}
  std::string name() const override { return "MatchRecorder"; }
  CheckStatus check(const Eigen::Isometry3d&, const Eigen::Isometry3d&, CheckerState& s) const override {
    seen_.emplace_back(s.fitness, s.rmse);
    return CheckStatus::Continue;
  }
  bool uses_match_statistics() const override { return true; }

 private:
  std::vector<Eigen::Vector2d>& seen_;
};

// The checkers get the first iteration's matched fraction and RMS distance as a brute-force nearest-neighbour
// search finds them; with Open3D's criteria the registration stops when they stop changing, at the truth.
TEST(Icp, ErrorChangeCheckerStopsWhenTheMatchesStopChanging) {
  const OutlierPair p = make_outlier_pair(11);
  const float max_dist = 0.5f;
  Pipeline pipeline = parse_pipeline(R"(
matcher: {KDTreeMatcher: {knn: 1, maxDist: 0.5}}
outlierFilters: [{RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}}]
errorMinimizer: PointToPlaneErrorMinimizer
transformationCheckers:
  - ErrorChangeTransformationChecker: {maxFitnessChange: 1e-6, maxRmseChange: 1e-6}
  - CounterTransformationChecker: {maxIterationCount: 100}
)");
  std::vector<Eigen::Vector2d> seen;
  pipeline.checkers.push_back(std::make_shared<MatchRecorder>(seen));
  const Result r = Icp(pipeline)(p.reading, p.reference);
  ASSERT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_NE(r.message.find("ErrorChangeTransformationChecker"), std::string::npos) << r.message;
  EXPECT_LT(translation_error(p.truth, r.transform), 0.01);
  EXPECT_LT(rotation_error(p.truth, r.transform), 0.002);
  ASSERT_EQ(seen.size(), static_cast<size_t>(r.iterations));
  ASSERT_GE(seen.size(), 2u);
  EXPECT_LT((seen.back() - seen[seen.size() - 2]).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT((seen[1] - seen[0]).cwiseAbs().maxCoeff(), 1e-6);  // it did not stop before the matches settled

  Index matched = 0;
  double squares = 0;
  for (Index i = 0; i < p.reading.size(); ++i) {
    const double d2 = (p.reference.points.colwise() - p.reading.points.col(i)).colwise().squaredNorm().minCoeff();
    if (d2 > double(max_dist) * max_dist) continue;
    ++matched;
    squares += d2;
  }
  ASSERT_GT(matched, 0);
  ASSERT_LT(matched, p.reading.size());  // the gate matters
  EXPECT_NEAR(seen[0].x(), double(matched) / double(p.reading.size()), 1.5 / double(p.reading.size()));
  EXPECT_NEAR(seen[0].y(), std::sqrt(squares / double(matched)), 1e-4 * seen[0].y());
}

TEST(Icp, SameSeedSameResult) {
  const Icp icp(default_pipeline());
  PointCloud ref = make_room(15000, 3), read = make_room(15000, 4);
  read.normals.resize(3, 0);
  ref.normals.resize(3, 0);
  const Eigen::Isometry3d T0 = random_transform(9, 0.2, 5);
  const Result a = icp(read, ref, T0, 42), b = icp(read, ref, T0, 42);
  EXPECT_TRUE(a.transform.matrix() == b.transform.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
}

// A start prepared once and given to align changes nothing, for several filters; another start's is refused.
TEST(Icp, PreparedStartGivesTheSameResult) {
  PointCloud ref = make_room(15000, 3), read = make_room(15000, 4);
  read.normals.resize(3, 0);
  ref.normals.resize(3, 0);
  const Icp base(default_pipeline());
  const auto reference = base.prepare_reference(ref);
  const PointCloud reading = base.filter_reading(read);
  const Eigen::Isometry3d T0 = random_transform(9, 0.5, 15);
  const auto start = base.prepare_start(reading, *reference, T0);
  for (const char* filter : {"RobustOutlierFilter: {robustFct: cauchy, tuning: 0.8, scaleEstimator: mad}",
                             "TrimmedDistOutlierFilter: {ratio: 0.7}", "MaxDistOutlierFilter: {maxDist: 0.3}"}) {
    Pipeline p = default_pipeline();
    p.outlier_filters = parse_pipeline(std::string("outlierFilters:\n  - ") + filter +
                                       "\nerrorMinimizer: PointToPlaneErrorMinimizer\n"
                                       "transformationCheckers:\n  - CounterTransformationChecker: {maxIterationCount: 40}\n",
                                       "test")
                            .outlier_filters;
    const Icp icp(p);
    const Result alone = icp.align(reading, *reference, T0), shared = icp.align(reading, *reference, T0, start.get());
    EXPECT_TRUE(alone.transform.matrix() == shared.transform.matrix()) << filter;
    EXPECT_EQ(alone.iterations, shared.iterations) << filter;
    EXPECT_LT(shared.knn_searches, alone.knn_searches) << filter;  // the start's searches were not repeated
  }
  EXPECT_THROW(base.align(reading, *reference, random_transform(10, 0.5, 15), start.get()), Error);
}

TEST(Icp, EmptyReadingFailsClearly) {
  const Icp icp(default_pipeline());
  const auto ref = icp.prepare_reference(make_room(5000, 1));
  const Result r = icp.align(PointCloud{}, *ref);
  EXPECT_EQ(r.status, Status::Failed);
  EXPECT_NE(r.message.find("empty"), std::string::npos);
}

TEST(Icp, ReadingOutOfReachFailsClearly) {
  const Icp icp(parse_pipeline(R"(
matcher: {KDTreeMatcher: {knn: 1, maxDist: 0.5}}
errorMinimizer: PointToPointErrorMinimizer
transformationCheckers: [CounterTransformationChecker]
)"));
  const auto ref = icp.prepare_reference(make_room(2000, 1));
  PointCloud far = make_room(2000, 2);
  far.points.array() += 100.f;
  const Result r = icp.align(far, *ref);
  EXPECT_EQ(r.status, Status::Failed);
  EXPECT_NE(r.message.find("maxDist"), std::string::npos);
}

TEST(Icp, PointToPlaneWithoutReferenceNormalsIsAnError) {
  const Icp icp(parse_pipeline("errorMinimizer: PointToPlaneErrorMinimizer\ntransformationCheckers: [CounterTransformationChecker]\n"));
  PointCloud ref = make_room(1000, 1);
  ref.normals.resize(3, 0);
  try {
    icp.prepare_reference(ref);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SurfaceNormalDataPointsFilter"), std::string::npos);
  }
}

// Real scans: from the identity and from 16 of the paper's perturbations around that answer, the default
// pipeline lands on the same transform (the reading filters' seed fixed, so only the start changes).
class RealPair : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(RealPair, SixteenPerturbedStartsAgree) {
  const PointCloud reference = read_cloud(data_path(GetParam().first));
  const PointCloud reading = read_cloud(data_path(GetParam().second));
  const Icp icp(default_pipeline());
  const auto ref = icp.prepare_reference(reference);
  const PointCloud filtered = icp.filter_reading(reading, 7);
  const Result base = icp.align(filtered, *ref);
  ASSERT_EQ(base.status, Status::Converged) << base.message;
  double worst_t = 0, worst_r = 0;
  for (int i = 0; i < 16; ++i) {
    const Eigen::Isometry3d start = base.transform * random_transform(100 + i, 1.0, 25.0);
    const Result r = icp.align(filtered, *ref, start);
    EXPECT_TRUE(r.ok()) << r.message;
    worst_t = std::max(worst_t, translation_error(base.transform, r.transform));
    worst_r = std::max(worst_r, rotation_error(base.transform, r.transform));
  }
  RecordProperty("worst_translation_mm", std::to_string(worst_t * 1e3));
  RecordProperty("worst_rotation_deg", std::to_string(worst_r * 180 / M_PI));
  EXPECT_LT(worst_t, 0.005);
  EXPECT_LT(worst_r, 0.05 * M_PI / 180);
}

INSTANTIATE_TEST_SUITE_P(
    Libpointmatcher, RealPair,
    ::testing::Values(std::make_pair("libpointmatcher/outdoor-cloud.00000.vtk", "libpointmatcher/outdoor-cloud.00001.vtk"),
                      std::make_pair("libpointmatcher/indoor-cloud_0.vtk", "libpointmatcher/indoor-cloud_1.vtk")),
    [](const auto& info) { return std::string(info.param.first).find("outdoor") != std::string::npos ? "outdoor" : "indoor"; });
