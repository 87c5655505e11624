// Speed of single stages: the point-to-plane solve, kNN queries, the all-kNN of SurfaceNormal and data filters.
// Run: build/bench/bench_stages
#include <benchmark/benchmark.h>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/filters/add_descriptor.hpp"
#include "robicp/filters/angle_limit.hpp"
#include "robicp/filters/covariance_sampling.hpp"
#include "robicp/filters/cut_at_descriptor_threshold.hpp"
#include "robicp/filters/incidence_angle.hpp"
#include "robicp/filters/normal_space.hpp"
#include "robicp/filters/octree_grid.hpp"
#include "robicp/filters/orientation.hpp"
#include "robicp/filters/remove_sensor_bias.hpp"
#include "robicp/filters/surface_normal.hpp"
#include "robicp/io/io.hpp"
#include "robicp/matching/kdtree.hpp"
#include "robicp/minimizers/point_to_plane.hpp"
#include "robicp/outliers/scale.hpp"
#include "robicp/util/random.hpp"

using namespace robicp;

namespace {
const PointCloud& outdoor(int i) {
  static const PointCloud c[2] = {read_cloud(std::string(ROBICP_DATA_DIR) + "/libpointmatcher/outdoor-cloud.00000.vtk"),
                                  read_cloud(std::string(ROBICP_DATA_DIR) + "/libpointmatcher/outdoor-cloud.00001.vtk")};
  return c[i];
}

// One solve of the 6x6 point-to-plane system over `n` pairs (reference ids scattered, as after matching).
void BM_PointToPlaneSolve(benchmark::State& state) {
  const Index n = state.range(0);
  Rng rng(1);
  Matrix3Xf reading(3, n), reference(3, n), normals(3, n);
  for (Index i = 0; i < n; ++i) {
    reference.col(i) = Eigen::Vector3f(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-2, 5));
    normals.col(i) = Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal()).normalized();
    reading.col(i) = reference.col(i) + 0.01f * Eigen::Vector3f(rng.normal(), rng.normal(), rng.normal());
  }
  std::vector<int> rid(static_cast<size_t>(n)), qid(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) {
    rid[static_cast<size_t>(i)] = static_cast<int>(i);
    qid[static_cast<size_t>(i)] = static_cast<int>(rng.next() % static_cast<std::uint64_t>(n));
  }
  const Eigen::ArrayXf w = Eigen::ArrayXf::Ones(n);
  const MatchedPairs pairs{reading, reference, &normals, rid, qid, w};
  const PointToPlaneErrorMinimizer m(false, false, 1e-3);
  for (auto _ : state) benchmark::DoNotOptimize(m.solve(pairs));
  state.counters["ns_per_pair"] = benchmark::Counter(1e-9 * static_cast<double>(n),
                                                     benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// k nearest of every point of scan 1 (moved by `offset` m / 20*offset deg) in the tree of scan 0.
void BM_KnnQuery(benchmark::State& state) {
  const KdTree tree(outdoor(0).points);
  const int k = static_cast<int>(state.range(0));
  const double off = static_cast<double>(state.range(1)) / 100.0;
  const Eigen::Isometry3d T = random_perturbation(3, off, 20 * off);
  const Matrix3Xf q = (T.linear().cast<float>() * outdoor(1).points).colwise() + T.translation().cast<float>();
  std::vector<int> ids(static_cast<size_t>(k));
  std::vector<float> d2(static_cast<size_t>(k));
  for (auto _ : state)
    for (Index i = 0; i < q.cols(); ++i) tree.knn(q.col(i).data(), k, ids.data(), d2.data());
  state.counters["ns_per_query"] = benchmark::Counter(1e-9 * static_cast<double>(q.cols()),
                                                      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// SurfaceNormal's search: the k nearest of every point of the indoor scan 0 among its own points (its leaf size).
void BM_KnnAll(benchmark::State& state) {
  static const PointCloud cloud = read_cloud(std::string(ROBICP_DATA_DIR) + "/libpointmatcher/indoor-cloud_0.vtk");
  const KdTree tree(cloud.points, SurfaceNormalFilter::kTreeLeaf);
  const int k = static_cast<int>(state.range(0));
  std::vector<int> ids(static_cast<size_t>(k * cloud.size()));
  std::vector<float> d2(ids.size());
  for (auto _ : state) tree.knn_all(k, ids.data(), d2.data(), std::numeric_limits<float>::infinity());
  state.counters["ns_per_query"] = benchmark::Counter(1e-9 * static_cast<double>(cloud.size()),
                                                      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// The MAD scale of 57 000 errors (two medians, radix selection) against the same two medians by
// std::nth_element, the previous implementation: the ratio of the two is the gain per ICP iteration.
Eigen::ArrayXf errors(Index n) {
  Rng rng(2);
  Eigen::ArrayXf e(n);
  for (Index i = 0; i < n; ++i) e[i] = static_cast<float>(std::abs(rng.normal()) * 0.05 + (rng.uniform(0, 1) < 0.2 ? rng.uniform(0, 3) : 0));
  return e;
}
void BM_MadScaleRadix(benchmark::State& state) {
  const Eigen::ArrayXf e = errors(state.range(0));
  std::vector<float> scratch;
  for (auto _ : state) benchmark::DoNotOptimize(mad_scale(e, scratch));
}
void BM_MadScaleNthElement(benchmark::State& state) {
  const Eigen::ArrayXf e = errors(state.range(0));
  std::vector<float> v;
  for (auto _ : state) {
    v.assign(e.data(), e.data() + e.size());
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    const double m2 = static_cast<double>(*mid) * *mid;
    for (float& x : v) x = static_cast<float>(std::sqrt(std::abs(static_cast<double>(x) * x - m2)));
    std::nth_element(v.begin(), mid, v.end());
    benchmark::DoNotOptimize(*mid);
  }
}

// Outdoor scan 0 with what the descriptor filters need: normals (knn 10), observation directions (sensor at the
// origin) and incidence angles.
const PointCloud& outdoor_described() {
  static const PointCloud c = [] {
    PointCloud d = outdoor(0);
    Rng rng(1);
    SurfaceNormalOptions o;
    o.knn = 10;
    SurfaceNormalFilter(o).apply(d, rng);
    ObservationDirectionFilter().apply(d, rng);
    IncidenceAngleFilter().apply(d, rng);
    return d;
  }();
  return c;
}
// One data filter on a fresh copy of that cloud per iteration (the copy is not timed).
void run_filter(benchmark::State& state, const DataFilter& f) {
  Rng rng(1);
  for (auto _ : state) {
    state.PauseTiming();
    PointCloud c = outdoor_described();
    state.ResumeTiming();
    f.apply(c, rng);
    benchmark::DoNotOptimize(c.points.data());
  }
  state.counters["points"] = static_cast<double>(outdoor_described().size());
}
// OctreeGrid, at most 10 points per leaf, sampling method 0 first, 1 random, 2 centroid, 3 medoid.
void BM_OctreeGrid(benchmark::State& state) {
  OctreeGridOptions o;
  o.max_points = 10;
  o.sampling = static_cast<OctreeSampling>(state.range(0));
  run_filter(state, OctreeGridFilter(o));
}
void BM_NormalSpace(benchmark::State& state) { run_filter(state, NormalSpaceFilter(5000)); }
void BM_CovarianceSampling(benchmark::State& state) { run_filter(state, CovarianceSamplingFilter(5000)); }
void BM_IncidenceAngle(benchmark::State& state) { run_filter(state, IncidenceAngleFilter()); }
void BM_CutAtDescriptorThreshold(benchmark::State& state) {
  run_filter(state, CutAtDescriptorThresholdFilter("incidenceAngles", true, 1.0));
}
void BM_AddDescriptor(benchmark::State& state) { run_filter(state, AddDescriptorFilter("deviation", {1, 2, 3})); }
void BM_RemoveSensorBias(benchmark::State& state) { run_filter(state, RemoveSensorBiasFilter()); }
void BM_AngleLimit(benchmark::State& state) { run_filter(state, AngleLimitFilter({-90, 90, 0, 180}, false)); }
}  // namespace

BENCHMARK(BM_OctreeGrid)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NormalSpace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CovarianceSampling)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IncidenceAngle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CutAtDescriptorThreshold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AddDescriptor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemoveSensorBias)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AngleLimit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MadScaleRadix)->Arg(57000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MadScaleNthElement)->Arg(57000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PointToPlaneSolve)->Arg(57000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KnnQuery)->Args({1, 0})->Args({3, 0})->Args({4, 0})->Args({4, 30})->Args({4, 100})->Args({20, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnAll)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
