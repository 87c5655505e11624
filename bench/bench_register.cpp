// Speed of `register` with the paper's Table II pipeline + Cauchy MAD, one thread, on the real scans.
// Run: build/bench/bench_register (each registration benchmark: 2 rounds of the same 16 perturbed starts)
#include <benchmark/benchmark.h>

#include <memory>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/trace.hpp"

using namespace robicp;

namespace {
struct Pair {
  PointCloud reference, reading;
};

const Pair& pair(const std::string& name) {
  static std::map<std::string, Pair> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const std::string dir = std::string(ROBICP_DATA_DIR) + "/libpointmatcher/";
  Pair p;
  if (name == "outdoor") {
    p.reference = read_cloud(dir + "outdoor-cloud.00000.vtk");
    p.reading = read_cloud(dir + "outdoor-cloud.00001.vtk");
  } else {
    p.reference = read_cloud(dir + "indoor-cloud_0.vtk");
    p.reading = read_cloud(dir + "indoor-cloud_1.vtk");
  }
  return cache[name] = std::move(p);
}

const Icp& icp() {
  static const Icp instance(default_pipeline());
  return instance;
}

// Starts: the paper's perturbation (1 m, 25 deg) around the identity, seeded by the iteration number.
Eigen::Isometry3d start(std::uint64_t i) { return random_perturbation(1000 + i % 16, 1.0, 25.0); }

// Mean ICP iterations per registration and nanoseconds per kNN query (one query per reading point per iteration).
void report(benchmark::State& state, double iterations, double queries, double searches, double seconds_matching) {
  state.counters["icp_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["ns_per_knn_query"] = 1e9 * seconds_matching / std::max(1.0, queries);
  state.counters["tree_search_share"] = searches / std::max(1.0, queries);
}

// Runs `registration(i)` per benchmark iteration and reports ICP iterations and ns per kNN query.
template <class F>
void run(benchmark::State& state, F&& registration) {
  std::uint64_t i = 0;
  double iters = 0, match_s = 0, queries = 0, searches = 0;
  for (auto _ : state) {
    const Result r = registration(i++);
    benchmark::DoNotOptimize(r.transform);
    iters += r.iterations;
    match_s += r.times.matching;
    queries += r.iterations * static_cast<double>(r.reading_points);
    searches += static_cast<double>(r.knn_searches);
  }
  report(state, iters, queries, searches, match_s);
}

// End to end: filter both clouds, build the kd-tree, align (what `robicp register` does).
void BM_RegisterEndToEnd(benchmark::State& state, const std::string& name) {
  const Pair& p = pair(name);
  run(state, [&](std::uint64_t i) { return icp()(p.reading, p.reference, start(i), i); });
}

// Reference filtered and indexed once, as the study does: filter the reading, align.
void BM_RegisterReusedReference(benchmark::State& state, const std::string& name) {
  const Pair& p = pair(name);
  const auto ref = icp().prepare_reference(p.reference);
  run(state, [&](std::uint64_t i) { return icp().align(icp().filter_reading(p.reading, i), *ref, start(i)); });
}

// The study's unit of work: reference and reading filtered, each start prepared once (prepare_start);
// each benchmark iteration is one align, iterations 2.. of the loop, as every filter configuration runs them.
struct SharedStarts {
  std::shared_ptr<const Reference> ref;
  PointCloud reading;
  std::vector<std::shared_ptr<const PreparedStart>> starts;
};
SharedStarts shared_starts(const std::string& name) {
  const Pair& p = pair(name);
  SharedStarts s{icp().prepare_reference(p.reference), icp().filter_reading(p.reading, 1), {}};
  for (std::uint64_t i = 0; i < 16; ++i) s.starts.push_back(icp().prepare_start(s.reading, *s.ref, start(i)));
  return s;
}
void BM_AlignFromSharedStart(benchmark::State& state, const std::string& name) {
  const SharedStarts s = shared_starts(name);
  run(state, [&](std::uint64_t i) { return icp().align(s.reading, *s.ref, start(i), s.starts[i % 16].get()); });
}

// BM_AlignFromSharedStart with a RegistrationTrace recording every iteration (register --view, Python's
// iterations=True): what the observer costs when it is asked for.
void BM_AlignTraced(benchmark::State& state, const std::string& name) {
  const SharedStarts s = shared_starts(name);
  run(state, [&](std::uint64_t i) {
    RegistrationTrace trace;
    const IterationObserver observer = trace.observer();
    return icp().align(s.reading, *s.ref, start(i), s.starts[i % 16].get(), &observer);
  });
}

// Stage 1 alone on the reference (SurfaceNormal knn 20 + MaxDensity) and on the reading (+ RandomSampling).
void BM_FilterReference(benchmark::State& state, const std::string& name) {
  const Pair& p = pair(name);
  for (auto _ : state) benchmark::DoNotOptimize(icp().prepare_reference(p.reference));
}
void BM_FilterReading(benchmark::State& state, const std::string& name) {
  const Pair& p = pair(name);
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(icp().filter_reading(p.reading, ++i));
}
}  // namespace

// Registrations run a whole number of times over the 16 starts, so every run averages the same registrations.
constexpr int kRounds = 2 * 16;
BENCHMARK_CAPTURE(BM_RegisterEndToEnd, outdoor, std::string("outdoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_RegisterEndToEnd, indoor, std::string("indoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_RegisterReusedReference, outdoor, std::string("outdoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_RegisterReusedReference, indoor, std::string("indoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_AlignFromSharedStart, outdoor, std::string("outdoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_AlignFromSharedStart, indoor, std::string("indoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_AlignTraced, outdoor, std::string("outdoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_AlignTraced, indoor, std::string("indoor"))->Unit(benchmark::kMillisecond)->Iterations(kRounds);
BENCHMARK_CAPTURE(BM_FilterReference, outdoor, std::string("outdoor"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FilterReading, outdoor, std::string("outdoor"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FilterReference, indoor, std::string("indoor"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FilterReading, indoor, std::string("indoor"))->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
