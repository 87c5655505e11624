// Speed of single stages: the readers, the point-to-plane solve, kNN queries, the all-kNN of SurfaceNormal, and the
// data filters of libpointmatcher's ICP chain (the suite's parameters, or libpointmatcher's defaults) on an outdoor scan.
// Run: build/bench/bench_stages
#include <benchmark/benchmark.h>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/filters/data_filter.hpp"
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

// Reading the outdoor scan 1 (with its normals, as SurfaceNormal leaves it) written in one format: MB/s of file.
void read_format(benchmark::State& state, const std::string& ext,
                 const std::function<void(const std::string&, const PointCloud&)>& write) {
  static const PointCloud cloud = [] {
    PointCloud c = outdoor(1);
    c.normals = c.points.colwise().normalized();
    return c;
  }();
  const std::string path = (std::filesystem::temp_directory_path() / ("robicp_bench_read" + ext)).string();
  write(path, cloud);
  const auto bytes = static_cast<double>(std::filesystem::file_size(path));
  for (auto _ : state) benchmark::DoNotOptimize(read_cloud(path));
  state.counters["MB_per_s"] = benchmark::Counter(bytes * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove(path);
}
void BM_ReadVtk(benchmark::State& s) { read_format(s, ".vtk", [](auto& p, auto& c) { write_vtk(p, c); }); }
void BM_ReadPlyAscii(benchmark::State& s) {
  read_format(s, ".ply", [](auto& p, auto& c) { write_ply(p, c, PlyEncoding::Ascii); });
}
void BM_ReadPlyBinary(benchmark::State& s) { read_format(s, ".ply", [](auto& p, auto& c) { write_ply(p, c); }); }
void BM_ReadPcdAscii(benchmark::State& s) {
  read_format(s, ".pcd", [](auto& p, auto& c) { write_pcd(p, c, PcdEncoding::Ascii); });
}
void BM_ReadPcdBinary(benchmark::State& s) { read_format(s, ".pcd", [](auto& p, auto& c) { write_pcd(p, c); }); }
void BM_ReadCsv(benchmark::State& s) { read_format(s, ".csv", [](auto& p, auto& c) { write_csv(p, c); }); }
void BM_ReadXyz(benchmark::State& s) { read_format(s, ".xyz", [](auto& p, auto& c) { write_xyz(p, c); }); }
void BM_ReadKittiBin(benchmark::State& s) {
  read_format(s, ".bin", [](auto& p, auto& c) { write_kitti_bin(p, c); });
}

// One data filter, built by the registry as a config names it, on outdoor scan 0 (a fresh copy per run, not timed)
// after the filters of `before` (not timed), which add what it reads, as the suite's chains do.
using ParamMap = std::map<std::string, std::string>;
using Before = std::vector<std::pair<std::string, ParamMap>>;
void BM_DataFilter(benchmark::State& state, const std::string& name, const ParamMap& params, const Before& before) {
  Registry<DataFilter> registry("data filter");
  register_data_filters(registry);
  const std::unique_ptr<DataFilter> filter = registry.create(name, params);
  PointCloud input = outdoor(0);
  Rng rng(1);
  for (const auto& [prior, prior_params] : before) registry.create(prior, prior_params)->apply(input, rng);
  Index kept = 0;
  for (auto _ : state) {
    state.PauseTiming();
    PointCloud cloud = input;
    state.ResumeTiming();
    filter->apply(cloud, rng);
    kept = cloud.size();
  }
  state.counters["points_kept"] = static_cast<double>(kept);
}
const Before kNormals = {{"SurfaceNormalDataPointsFilter", {{"knn", "10"}}}};
const Before kNormalsAndAngles = {{"SurfaceNormalDataPointsFilter", {{"knn", "10"}}},
                                  {"ObservationDirectionDataPointsFilter", {}},
                                  {"IncidenceAngleDataPointsFilter", {}}};
}  // namespace

// The suite's parameters (icp_data/*.yaml).
BENCHMARK_CAPTURE(BM_DataFilter, SamplingSurfaceNormal_bins, "SamplingSurfaceNormalDataPointsFilter",
                  {{"knn", "10"}, {"ratio", "0.666666"}, {"samplingMethod", "1"}, {"averageExistingDescriptors", "0"}},
                  {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, SamplingSurfaceNormal_random, "SamplingSurfaceNormalDataPointsFilter",
                  {{"knn", "10"}, {"ratio", "0.7"}, {"samplingMethod", "0"}}, {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, MaxQuantileOnAxis, "MaxQuantileOnAxisDataPointsFilter", {{"ratio", "0.72"}}, {})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DataFilter, MaxPointCount, "MaxPointCountDataPointsFilter", {{"maxCount", "500"}}, {})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DataFilter, FixStepSampling, "FixStepSamplingDataPointsFilter",
                  {{"startStep", "10"}, {"endStep", "10"}, {"stepMult", "1"}}, {})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DataFilter, DistanceLimit, "DistanceLimitDataPointsFilter",
                  {{"dist", "200"}, {"removeInside", "0"}}, {})->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DataFilter, Shadow, "ShadowDataPointsFilter", {{"eps", "0.00001"}}, kNormals)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DataFilter, SimpleSensorNoise, "SimpleSensorNoiseDataPointsFilter", {{"gain", "2"}}, {})
    ->Unit(benchmark::kMicrosecond);
// libpointmatcher's defaults; Sphericality reads SurfaceNormal's eigenvalues.
BENCHMARK_CAPTURE(BM_DataFilter, Sphericality, "SphericalityDataPointsFilter", {},
                  {{"SurfaceNormalDataPointsFilter", {{"keepEigenValues", "1"}}}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, Elipsoids, "ElipsoidsDataPointsFilter", {}, {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, Gestalt, "GestaltDataPointsFilter", {}, {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, Saliency, "SaliencyDataPointsFilter", {}, {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, SpectralDecomposition, "SpectralDecompositionDataPointsFilter", {}, {})
    ->Unit(benchmark::kMillisecond);
// Sampling and descriptor filters (libpointmatcher's defaults unless given) after normals, observation
// directions and incidence angles.
BENCHMARK_CAPTURE(BM_DataFilter, OctreeGrid_first, "OctreeGridDataPointsFilter", {{"maxPointByNode", "10"}},
                  kNormalsAndAngles)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, OctreeGrid_random, "OctreeGridDataPointsFilter",
                  {{"maxPointByNode", "10"}, {"samplingMethod", "1"}}, kNormalsAndAngles)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, OctreeGrid_centroid, "OctreeGridDataPointsFilter",
                  {{"maxPointByNode", "10"}, {"samplingMethod", "2"}}, kNormalsAndAngles)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, OctreeGrid_medoid, "OctreeGridDataPointsFilter",
                  {{"maxPointByNode", "10"}, {"samplingMethod", "3"}}, kNormalsAndAngles)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, NormalSpace, "NormalSpaceDataPointsFilter", {}, kNormalsAndAngles)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, CovarianceSampling, "CovarianceSamplingDataPointsFilter", {}, kNormalsAndAngles)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, IncidenceAngle, "IncidenceAngleDataPointsFilter", {}, kNormalsAndAngles)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, CutAtDescriptorThreshold, "CutAtDescriptorThresholdDataPointsFilter",
                  {{"descName", "incidenceAngles"}, {"threshold", "1"}}, kNormalsAndAngles)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, AddDescriptor, "AddDescriptorDataPointsFilter",
                  {{"descriptorName", "deviation"}, {"descriptorDimension", "3"}, {"descriptorValues", "[1, 2, 3]"}},
                  kNormalsAndAngles)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, RemoveSensorBias, "RemoveSensorBiasDataPointsFilter", {}, kNormalsAndAngles)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DataFilter, AngleLimit, "AngleLimitDataPointsFilter",
                  {{"phiMin", "-90"}, {"phiMax", "90"}, {"thetaMin", "0"}, {"thetaMax", "180"}, {"removeInside", "0"}},
                  kNormalsAndAngles)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_ReadVtk)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPcdAscii)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPcdBinary)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadXyz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadKittiBin)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MadScaleRadix)->Arg(57000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MadScaleNthElement)->Arg(57000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PointToPlaneSolve)->Arg(57000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KnnQuery)->Args({1, 0})->Args({3, 0})->Args({4, 0})->Args({4, 30})->Args({4, 100})->Args({20, 0})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnAll)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
