// Data association and outlier stages beyond the errors: KDTreeVarDistMatcher, NullMatcher, and the filters that
// read the matched pairs (SurfaceNormalOutlierFilter, GenericDescriptorOutlierFilter), plus MinDistOutlierFilter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <utility>

#include "robicp/outliers/generic_descriptor.hpp"
#include "robicp/outliers/min_dist.hpp"
#include "robicp/outliers/surface_normal_outlier.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;
using namespace robicp::test;

namespace {
std::unique_ptr<OutlierFilter> create(const std::string& module, const std::map<std::string, std::string>& params) {
  return registries().outlier_filters.create(module, params);
}

// Hand-built pairs: pair m joins reading point m to reference point m.
struct Pairs {
  std::vector<int> reading_ids, reference_ids;
  Matrix3Xf reading_normals, reference_normals;
  std::map<std::string, Eigen::MatrixXf> reading_descriptors, reference_descriptors;
  MatchView view() const {
    return {&reading_ids,       &reference_ids,       &reading_normals,
            &reference_normals, &reading_descriptors, &reference_descriptors};
  }
  void resize(int n) {
    reading_ids.resize(static_cast<size_t>(n));
    reference_ids.resize(static_cast<size_t>(n));
    for (int m = 0; m < n; ++m) reading_ids[static_cast<size_t>(m)] = reference_ids[static_cast<size_t>(m)] = m;
  }
};

Eigen::ArrayXf weigh(const OutlierFilter& f, const Pairs& pairs) {
  const MatchView view = pairs.view();
  OutlierState state;
  state.matches = &view;
  const Eigen::ArrayXf errors = Eigen::ArrayXf::Ones(static_cast<Index>(pairs.reading_ids.size()));
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(errors.size());
  f.apply(errors, state, w);
  return w;
}

Eigen::Vector3f at_angle(double a) {
  return Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0);
}
}  // namespace

// ================================================================= SurfaceNormalOutlierFilter

TEST(SurfaceNormalOutlierFilter, KeepsAnglesBelowMaxAngleAndRejectsAbove) {
  const double max_angle = 0.42;
  Pairs p;
  p.resize(6);
  const double angles[] = {0, max_angle - 1e-3, max_angle + 1e-3, M_PI / 2, M_PI, -(max_angle - 1e-3)};
  p.reading_normals = Matrix3Xf(3, 6);
  p.reference_normals = Matrix3Xf(3, 6);
  for (int m = 0; m < 6; ++m) {
    p.reading_normals.col(m) = 2.5f * at_angle(0.3);  // not unit: the filter compares unit normals
    p.reference_normals.col(m) = at_angle(0.3 + angles[m]);
  }
  const auto f = create("SurfaceNormalOutlierFilter", {{"maxAngle", "0.42"}});
  const Eigen::ArrayXf w = weigh(*f, p);
  const float expected[] = {1, 1, 0, 0, 0, 1};  // opposite normals count as an angle of pi
  for (int m = 0; m < 6; ++m) EXPECT_EQ(w[m], expected[m]) << "angle " << angles[m];
}

TEST(SurfaceNormalOutlierFilter, SpecIsLibpointmatchers) {
  const ModuleSpec* spec = registries().outlier_filters.find("SurfaceNormalOutlierFilter");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(std::stod(spec->validate({}).values().at("maxAngle")), 1.57);
  EXPECT_THROW(spec->validate({{"maxAngle", "3.2"}}), ConfigError);
  EXPECT_THROW(spec->validate({{"maxAngle", "-0.1"}}), ConfigError);
  EXPECT_TRUE(create("SurfaceNormalOutlierFilter", {})->match_needs().reading_normals);
  EXPECT_TRUE(create("SurfaceNormalOutlierFilter", {})->match_needs().reference_normals);
}

TEST(SurfaceNormalOutlierFilter, WithoutTheLoopsPairsItThrows) {
  const auto f = create("SurfaceNormalOutlierFilter", {});
  OutlierState state;
  Eigen::ArrayXf w = Eigen::ArrayXf::Ones(3);
  EXPECT_THROW(f->apply(Eigen::ArrayXf::Ones(3), state, w), Error);
}

// ================================================================= GenericDescriptorOutlierFilter

TEST(GenericDescriptorOutlierFilter, HardThresholdAboveOrBelow) {
  Pairs p;
  p.resize(4);
  p.reference_ids = {3, 2, 1, 0};  // reference point of each pair: the descriptor is read through it
  p.reference_descriptors["d"] = (Eigen::MatrixXf(1, 4) << 0.05f, 0.1f, 0.5f, 2.f).finished();
  const auto larger = create("GenericDescriptorOutlierFilter", {{"descName", "d"}, {"threshold", "0.1"}});
  const Eigen::ArrayXf wl = weigh(*larger, p);  // values 2, 0.5, 0.1, 0.05: kept if > 0.1
  EXPECT_EQ(wl[0], 1);
  EXPECT_EQ(wl[1], 1);
  EXPECT_EQ(wl[2], 0);
  EXPECT_EQ(wl[3], 0);
  const auto smaller =
      create("GenericDescriptorOutlierFilter", {{"descName", "d"}, {"threshold", "0.1"}, {"useLargerThan", "0"}});
  const Eigen::ArrayXf ws = weigh(*smaller, p);  // kept if < 0.1
  EXPECT_EQ(ws[0], 0);
  EXPECT_EQ(ws[1], 0);
  EXPECT_EQ(ws[2], 0);
  EXPECT_EQ(ws[3], 1);
}

TEST(GenericDescriptorOutlierFilter, SoftThresholdIsTheValueOverTheLargestOne) {
  Pairs p;
  p.resize(3);
  p.reading_ids = {2, 0, 0};  // two pairs of reading point 0
  p.reading_descriptors["w"] = (Eigen::MatrixXf(1, 3) << 1.f, 7.f, 4.f).finished();
  const auto f =
      create("GenericDescriptorOutlierFilter", {{"source", "reading"}, {"descName", "w"}, {"useSoftThreshold", "1"}});
  const Eigen::ArrayXf w = weigh(*f, p);
  EXPECT_FLOAT_EQ(w[0], 1.f);  // 4 / 4: reading point 1 (value 7) has no pair, so the largest is 4
  EXPECT_FLOAT_EQ(w[1], 0.25f);
  EXPECT_FLOAT_EQ(w[2], 0.25f);
  EXPECT_EQ(f->match_needs().reading_descriptors.at(0).name, "w");
  EXPECT_EQ(f->match_needs().reading_descriptors.at(0).rows, 1);
}

TEST(GenericDescriptorOutlierFilter, SpecIsLibpointmatchers) {
  const ModuleSpec* spec = registries().outlier_filters.find("GenericDescriptorOutlierFilter");
  ASSERT_NE(spec, nullptr);
  const auto d = spec->validate({}).values();
  EXPECT_EQ(d.at("source"), "reference");
  EXPECT_EQ(d.at("descName"), "none");
  EXPECT_EQ(std::stod(d.at("threshold")), 0.1);
  EXPECT_FALSE(spec->validate({}).get_bool("useSoftThreshold"));
  EXPECT_TRUE(spec->validate({}).get_bool("useLargerThan"));
  EXPECT_THROW(spec->validate({{"source", "map"}}), ConfigError);
  EXPECT_THROW(spec->validate({{"threshold", "0"}}), ConfigError);
}

// ================================================================= MinDistOutlierFilter

TEST(MinDistOutlierFilter, RejectsMatchesCloserThanMinDist) {
  const auto f = create("MinDistOutlierFilter", {{"minDist", "1"}});
  const Eigen::ArrayXf d = (Eigen::ArrayXf(5) << 0.5f, 0.999f, 1.f, 1.001f, 2.f).finished();
  Eigen::ArrayXf w = Eigen::ArrayXf::Constant(5, 0.5f);
  OutlierState state;
  f->apply(d, state, w);
  const float expected[] = {0, 0, 0.5f, 0.5f, 0.5f};  // multiplies what the filters before it gave
  for (int i = 0; i < 5; ++i) EXPECT_EQ(w[i], expected[i]) << d[i];
  EXPECT_EQ(std::stod(registries().outlier_filters.find("MinDistOutlierFilter")->validate({}).values().at("minDist")),
            1.0);
  EXPECT_THROW(create("MinDistOutlierFilter", {{"minDist", "0"}}), ConfigError);
}

// ================================================================= matchers

namespace {
const char* kOnePass = R"(
errorMinimizer: PointToPointErrorMinimizer
transformationCheckers:
  - CounterTransformationChecker: {maxIterationCount: 1}
)";

// Records the pairs of the first iteration as (reading index in the caller's order, reference index): it asks for
// the reading's "index" descriptor, which must reach it in the loop's order.
class PairRecorder : public OutlierFilter {
 public:
  explicit PairRecorder(std::set<std::pair<int, int>>* out) : out_(out) {}
  std::string name() const override { return "PairRecorder"; }
  MatchNeeds match_needs() const override {
    MatchNeeds n;
    n.reading_descriptors.push_back({"index", 1});
    return n;
  }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf&) const override {
    if (state.iteration != 0) return;
    const MatchView& v = *state.matches;
    const Eigen::MatrixXf& index = v.descriptor(true, "index", name());
    for (Index m = 0; m < errors.size(); ++m)
      out_->insert({static_cast<int>(index(0, (*v.reading_ids)[static_cast<size_t>(m)])),
                    (*v.reference_ids)[static_cast<size_t>(m)]});
  }

 private:
  std::set<std::pair<int, int>>* out_;
};

PointCloud random_cloud(int n, std::uint64_t seed, double half) {
  Rng rng(seed);
  PointCloud c;
  c.points.resize(3, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r) c.points(r, i) = static_cast<float>(rng.uniform(-half, half));
  return c;
}
}  // namespace

TEST(KDTreeVarDistMatcher, DropsExactlyTheMatchesBeyondEachPointsOwnDistance) {
  const int k = 4;
  const PointCloud reference = random_cloud(3000, 1, 2.0);
  PointCloud reading = random_cloud(500, 2, 2.2);
  Rng rng(3);
  Eigen::MatrixXf own(1, reading.size()), index(1, reading.size());
  for (Index i = 0; i < reading.size(); ++i) {
    own(0, i) = static_cast<float>(rng.uniform(0.0, 0.35));
    index(0, i) = static_cast<float>(i);
  }
  own(0, 7) = std::numeric_limits<float>::infinity();  // this one keeps its k nearest
  reading.set_descriptor("maxSearchDist", own);
  reading.set_descriptor("index", index);

  Pipeline p = parse_pipeline("matcher: {KDTreeVarDistMatcher: {knn: 4}}\n" + std::string(kOnePass));
  std::set<std::pair<int, int>> seen;
  p.outlier_filters.push_back(std::make_shared<PairRecorder>(&seen));
  const Icp icp(p);
  icp(reading, reference);

  std::set<std::pair<int, int>> expected;  // brute force: the k nearest, kept within the point's own distance
  for (Index i = 0; i < reading.size(); ++i) {
    std::vector<std::pair<float, int>> d;
    for (Index j = 0; j < reference.size(); ++j)
      d.push_back({(reading.points.col(i) - reference.points.col(j)).squaredNorm(), static_cast<int>(j)});
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    for (int j = 0; j < k; ++j)
      if (d[static_cast<size_t>(j)].first <= own(0, i) * own(0, i))
        expected.insert({static_cast<int>(i), d[static_cast<size_t>(j)].second});
  }
  EXPECT_GT(expected.size(), 100u);
  EXPECT_LT(expected.size(), static_cast<size_t>(k * reading.size()) / 2);
  EXPECT_EQ(seen, expected);
}

namespace {
// Keeps the reading normals the first iteration's pairs see.
class NormalRecorder : public OutlierFilter {
 public:
  explicit NormalRecorder(std::vector<Eigen::Vector3f>* out) : out_(out) {}
  std::string name() const override { return "NormalRecorder"; }
  MatchNeeds match_needs() const override {
    MatchNeeds n;
    n.reading_normals = true;
    return n;
  }
  void apply(const Eigen::ArrayXf& errors, OutlierState& state, Eigen::ArrayXf&) const override {
    if (state.iteration != 0) return;
    for (Index m = 0; m < errors.size(); ++m)
      out_->push_back(state.matches->reading_normals->col((*state.matches->reading_ids)[static_cast<size_t>(m)]));
  }

 private:
  std::vector<Eigen::Vector3f>* out_;
};
}  // namespace

TEST(MatchView, ReadingNormalsAreRotatedByTheCurrentEstimate) {
  PointCloud reading = random_cloud(200, 7, 1.0);
  reading.normals = Matrix3Xf::Zero(3, reading.size());
  reading.normals.row(0).setOnes();  // every normal +x
  Pipeline p = parse_pipeline("matcher: {KDTreeMatcher: {knn: 2}}\n" + std::string(kOnePass));
  std::vector<Eigen::Vector3f> seen;
  p.outlier_filters.push_back(std::make_shared<NormalRecorder>(&seen));
  const Eigen::Isometry3d quarter_turn(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Icp icp(p);
  icp(reading, random_cloud(500, 8, 1.0), quarter_turn);
  ASSERT_EQ(seen.size(), 400u);
  for (const Eigen::Vector3f& n : seen) EXPECT_LT((n - Eigen::Vector3f::UnitY()).norm(), 1e-6f) << n.transpose();
}

TEST(KDTreeVarDistMatcher, MissingDescriptorIsAnErrorNamingIt) {
  const Icp icp(parse_pipeline("matcher: {KDTreeVarDistMatcher: {maxDistField: radius}}\n" + std::string(kOnePass)));
  const PointCloud cloud = random_cloud(100, 4, 1.0);
  try {
    icp(cloud, cloud);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'radius'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("KDTreeVarDistMatcher"), std::string::npos) << e.what();
  }
}

TEST(NullMatcher, RegistrationFailsWithItsMessage) {
  const Icp icp(parse_pipeline("matcher: NullMatcher\n" + std::string(kOnePass)));
  const PointCloud cloud = random_cloud(100, 5, 1.0);
  const Result r = icp(cloud, cloud);
  EXPECT_EQ(r.status, Status::Failed);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NE(r.message.find("NullMatcher"), std::string::npos) << r.message;
  EXPECT_TRUE(r.transform.matrix() == Eigen::Matrix4d::Identity());
}

TEST(Matchers, ConfigNamesAndRangesAreLibpointmatchers) {
  const Pipeline var =
      parse_pipeline("matcher: {KDTreeVarDistMatcher: {knn: 2, epsilon: 1, searchType: 2}}\n" + std::string(kOnePass));
  EXPECT_EQ(var.matcher.kind, MatcherKind::KDTreeVarDist);
  EXPECT_EQ(var.matcher.knn, 2);
  EXPECT_EQ(var.matcher.max_dist_field, "maxSearchDist");
  EXPECT_EQ(parse_pipeline("matcher: {KDTreeMatcher: {maxDist: 0}}\n" + std::string(kOnePass)).matcher.max_dist, 0.f);
  try {
    parse_pipeline("matcher: BruteForceMatcher\n" + std::string(kOnePass));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    for (const char* name : {"KDTreeMatcher", "KDTreeVarDistMatcher", "NullMatcher"})
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

// ================================================================= in the loop

namespace {
const char* kPointToPlane = R"(
matcher: {KDTreeMatcher: {knn: 1}}
outlierFilters:
  - SurfaceNormalOutlierFilter: {maxAngle: 0.5}
errorMinimizer: PointToPlaneErrorMinimizer
transformationCheckers:
  - DifferentialTransformationChecker: {minDiffRotErr: 0.00001, minDiffTransErr: 0.00001, smoothLength: 2}
  - CounterTransformationChecker: {maxIterationCount: 100}
)";

// kPointToPlane with another outlier filter.
Pipeline with_filter(const std::string& filter) {
  std::string config = kPointToPlane;
  const std::string mine = "SurfaceNormalOutlierFilter: {maxAngle: 0.5}";
  return parse_pipeline(config.replace(config.find(mine), mine.size(), filter));
}
}  // namespace

namespace {
// A room of `n` points with `extra` more, uniform in the box [lo, hi], whose normal is `normal`.
PointCloud room_and_box(int n, int extra, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                        const Eigen::Vector3f& normal, std::uint64_t seed) {
  const PointCloud room = make_room(n, seed);
  Rng rng(seed + 1);
  PointCloud c;
  c.points.resize(3, n + extra);
  c.normals.resize(3, n + extra);
  c.points.leftCols(n) = room.points;
  c.normals.leftCols(n) = room.normals;
  for (int i = n; i < n + extra; ++i) {
    for (int r = 0; r < 3; ++r) c.points(r, i) = static_cast<float>(rng.uniform(lo[r], hi[r]));
    c.normals.col(i) = normal;
  }
  return c;
}

// `filter` registers `reading` (the room seen from `truth`, and points the reference has not) within 5 mm and
// 0.1 degree, where L2 on the same matches is off by more than 2 cm.
void expect_recovered(const std::string& filter, PointCloud reading, std::uint64_t seed) {
  const PointCloud reference = make_room(20000, seed);
  const Eigen::Isometry3d truth = random_transform(seed, 0.2, 5.0);
  reading.transform(truth.inverse());
  const Result r = Icp(with_filter(filter))(reading, reference);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(translation_error(truth, r.transform), 0.005);
  EXPECT_LT(rotation_error(truth, r.transform), 0.1 * M_PI / 180);
  const Result l2 = Icp(with_filter("NullOutlierFilter"))(reading, reference);
  EXPECT_GT(translation_error(truth, l2.transform), 0.02);
}
}  // namespace

// The reading sees the room and, 12 cm above its floor, a sheet facing down (the underside of a thin slab the
// reference does not have). Its points match the floor, whose normal faces up: the filter drops them.
TEST(SurfaceNormalOutlierFilter, RegistrationRecoversAKnownTransformDespiteAnOppositeSheet) {
  const PointCloud reading = room_and_box(8000, 3000, {-3.5, -2.5, 0.12}, {0.5, 2.5, 0.12}, {0, 0, -1}, 22);
  expect_recovered("SurfaceNormalOutlierFilter: {maxAngle: 0.5}", reading, 21);
}

TEST(SurfaceNormalOutlierFilter, ReadingWithoutNormalsIsRefusedBeforeTheLoop) {
  const PointCloud reference = make_room(2000, 31);
  PointCloud reading = make_room(1000, 32);
  reading.normals.resize(3, 0);
  try {
    Icp(parse_pipeline(kPointToPlane))(reading, reference);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SurfaceNormalOutlierFilter on the reading needs normals"), std::string::npos)
        << e.what();
  }
}

TEST(GenericDescriptorOutlierFilter, ReferenceWithoutTheDescriptorIsRefusedWhenIndexed) {
  const Icp icp(parse_pipeline("outlierFilters:\n  - GenericDescriptorOutlierFilter: {descName: densities}\n" +
                               std::string(kOnePass)));
  try {
    icp.index_reference(random_cloud(100, 6, 1.0));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'densities'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keepDensities"), std::string::npos) << e.what();  // who makes it
  }
}

// The reading's clutter (30 % of its points) is marked by its descriptor: the hard threshold drops its matches.
TEST(GenericDescriptorOutlierFilter, RegistrationWithTheReadingsDescriptorIgnoresMarkedClutter) {
  PointCloud reading = room_and_box(7000, 3000, {1.0, -2.5, 0.3}, {3.5, 0, 2.5}, {1, 0, 0}, 42);
  Eigen::MatrixXf trust = Eigen::MatrixXf::Ones(1, reading.size());
  trust.rightCols(3000).setConstant(0.01f);
  reading.set_descriptor("trust", trust);
  expect_recovered("GenericDescriptorOutlierFilter: {source: reading, descName: trust, threshold: 0.5}", reading, 41);
}
