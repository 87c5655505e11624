// robicp vs libpointmatcher, module by module, on the same input with the same parameters.
// Each module runs alternately in robicp and libpointmatcher (A B A B ...); the table gives the minimum of each.
#include <pointmatcher/PointMatcher.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "matching/tracked_knn.hpp"
#include "robicp/io/io.hpp"
#include "robicp/matching/kdtree.hpp"
#include "robicp/pipeline/config.hpp"

namespace {

using PM = PointMatcher<float>;
using Raw = std::map<std::string, std::string>;
using robicp::PointCloud;
using Clock = std::chrono::steady_clock;

int g_reps = 9;

struct Row {
  Row(std::string m, std::string p) : module(std::move(m)), params(std::move(p)) {}
  std::string module, params;
  double robicp_ms = NAN, lpm_ms = NAN;
  std::string out, note;
};

// Runs `a` then `b` g_reps times each, alternating; returns the minimum of each in ms. `setup_*` is not timed.
struct Timed {
  std::function<void()> setup_a, run_a, setup_b, run_b;
};
std::pair<double, double> alternate(const Timed& t) {
  double best_a = INFINITY, best_b = INFINITY;
  auto once = [](const std::function<void()>& setup, const std::function<void()>& run) {
    if (setup) setup();
    const auto t0 = Clock::now();
    run();
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  for (int i = 0; i < g_reps; ++i) {
    best_a = std::min(best_a, once(t.setup_a, t.run_a));
    best_b = std::min(best_b, once(t.setup_b, t.run_b));
  }
  return {best_a, best_b};
}

PM::Parameters lpm_params(const Raw& raw) {
  PM::Parameters p;
  for (const auto& [k, v] : raw) p[k] = v;
  return p;
}

std::string params_text(const Raw& raw) {
  if (raw.empty()) return "defaults";
  std::string s;
  for (const auto& [k, v] : raw) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s;
}

// The same cloud as libpointmatcher's DataPoints: points, "normals" and every named descriptor.
PM::DataPoints to_lpm(const PointCloud& c) {
  PM::Matrix features(4, c.size());
  features.topRows(3) = c.points;
  features.row(3).setOnes();
  PM::DataPoints::Labels labels;
  for (const char* axis : {"x", "y", "z", "pad"}) labels.push_back(PM::DataPoints::Label(axis, 1));
  PM::DataPoints d(features, labels);
  if (c.has_normals()) d.addDescriptor("normals", c.normals);
  for (const auto& [name, values] : c.descriptors) d.addDescriptor(name, values);
  return d;
}

void apply_robicp(const std::string& name, const Raw& raw, PointCloud& cloud) {
  robicp::Rng rng(1);
  robicp::registries().data_filters.create(name, raw)->apply(cloud, rng);
}

// One data filter: robicp's from its registry, libpointmatcher's from its registrar, same name and parameters.
Row bench_filter(const std::string& name, const Raw& raw, const PointCloud& in_r, const PM::DataPoints& in_l,
                 const std::string& input) {
  Row row{name, params_text(raw) + (input.empty() ? "" : "; on " + input)};
  try {
    auto fr = robicp::registries().data_filters.create(name, raw);
    auto fl = PM::get().DataPointsFilterRegistrar.create(name, lpm_params(raw));
    PointCloud cr;
    PM::DataPoints cl;
    robicp::Rng rng(1);
    Timed t{[&] { cr = in_r; rng = robicp::Rng(1); }, [&] { fr->apply(cr, rng); },
            [&] { cl = in_l; }, [&] { fl->inPlaceFilter(cl); }};
    std::tie(row.robicp_ms, row.lpm_ms) = alternate(t);
    row.out = std::to_string(cr.size()) + " / " + std::to_string(cl.getNbPoints());
  } catch (const std::exception& e) {
    row.note = e.what();
  }
  return row;
}

struct Scene {
  PointCloud reading, reference;  // both with normals (SurfaceNormal knn 10, robicp's)
  PM::DataPoints lpm_reading, lpm_reference;
  std::vector<int> ids;          // reading point j's nearest reference point
  std::vector<float> dists2;
  Eigen::ArrayXf errors;         // |p - q|
  Eigen::ArrayXf weights;        // TrimmedDist 0.75 weights, for the minimizers
};

std::vector<Row> bench_matching(const Scene& s) {
  std::vector<Row> rows;
  {
    Row row{"KDTreeMatcher init (tree build)", "reference " + std::to_string(s.reference.size()) + " points"};
    std::unique_ptr<robicp::KdTree> tree;
    auto m = PM::get().MatcherRegistrar.create("KDTreeMatcher", lpm_params({{"knn", "1"}}));
    Timed t{{}, [&] { tree = std::make_unique<robicp::KdTree>(s.reference.points, robicp::MatcherOptions{}.leaf_size); },
            {}, [&] { m->init(s.lpm_reference); }};
    std::tie(row.robicp_ms, row.lpm_ms) = alternate(t);
    rows.push_back(row);
  }
  const robicp::KdTree tree(s.reference.points, robicp::MatcherOptions{}.leaf_size);
  for (int k : {1, 10}) {
    Row row{"KDTreeMatcher findClosests", "knn=" + std::to_string(k) + ", reading " +
                                              std::to_string(s.reading.size()) + " points, first search"};
    auto m = PM::get().MatcherRegistrar.create("KDTreeMatcher", lpm_params({{"knn", std::to_string(k)}}));
    m->init(s.lpm_reference);
    double sum_r = 0, sum_l = 0;
    // The loop's search: reading in spatial order, one TrackedKnn from scratch (its first update searches all).
    Timed t{{},
            [&] {
              const std::vector<robicp::Index> order = robicp::spatial_order(s.reading.points);
              robicp::Matrix3Xf sorted(3, s.reading.size());
              for (robicp::Index j = 0; j < s.reading.size(); ++j) sorted.col(j) = s.reading.points.col(order[j]);
              robicp::TrackedKnn knn(tree, k);
              knn.update(sorted);
              sum_r = std::accumulate(knn.dists2(0), knn.dists2(0) + k * s.reading.size(), 0.0);
            },
            {},
            [&] { sum_l = m->findClosests(s.lpm_reading).dists.cast<double>().sum(); }};
    std::tie(row.robicp_ms, row.lpm_ms) = alternate(t);
    char buf[96];
    std::snprintf(buf, sizeof buf, "sum d2 %.6g / %.6g", sum_r, sum_l);
    row.out = buf;
    rows.push_back(row);
  }
  return rows;
}

PM::Matches lpm_matches(const Scene& s) {
  const auto n = static_cast<int>(s.ids.size());
  PM::Matches::Dists d(1, n);
  PM::Matches::Ids ids(1, n);
  for (int j = 0; j < n; ++j) {
    d(0, j) = s.dists2[j];
    ids(0, j) = s.ids[j];
  }
  return PM::Matches(d, ids);
}

Row bench_outlier(const std::string& name, const Raw& raw, const Scene& s) {
  Row row{name, params_text(raw)};
  try {
    auto fr = robicp::registries().outlier_filters.create(name, raw);
    auto fl = PM::get().OutlierFilterRegistrar.create(name, lpm_params(raw));
    const PM::Matches matches = lpm_matches(s);
    std::vector<int> reading_ids(s.ids.size());
    std::iota(reading_ids.begin(), reading_ids.end(), 0);
    robicp::MatchView view;
    view.reading_ids = &reading_ids;
    view.reference_ids = &s.ids;
    view.reading_normals = &s.reading.normals;
    view.reference_normals = &s.reference.normals;
    robicp::OutlierState state;
    Eigen::ArrayXf w;
    PM::OutlierWeights wl;
    // A first iteration's state each run, but its scratch buffer kept, as the ICP loop keeps it.
    Timed t{[&] {
              std::vector<float> scratch = std::move(state.scratch);
              state = robicp::OutlierState{};
              state.scratch = std::move(scratch);
              state.point_to_point = &s.errors;
              if (fr->match_needs().any()) state.matches = &view;
              w.setOnes(s.errors.size());
            },
            [&] { fr->apply(s.errors, state, w); },
            {},
            [&] { wl = fl->compute(s.lpm_reading, s.lpm_reference, matches); }};
    std::tie(row.robicp_ms, row.lpm_ms) = alternate(t);
    char buf[96];
    std::snprintf(buf, sizeof buf, "sum w %.6g / %.6g", w.cast<double>().sum(), wl.cast<double>().sum());
    row.out = buf;
  } catch (const std::exception& e) {
    row.note = e.what();
  }
  return row;
}

Row bench_minimizer(const std::string& name, const Scene& s) {
  Row row{name, "one step, knn 1 matches, TrimmedDist 0.75 weights"};
  try {
    auto mr = robicp::registries().error_minimizers.create(name, {});
    auto ml = PM::get().ErrorMinimizerRegistrar.create(name);
    std::vector<int> reading_ids(s.ids.size());
    std::iota(reading_ids.begin(), reading_ids.end(), 0);
    const robicp::MatchedPairs pairs{s.reading.points, s.reference.points, &s.reference.normals,
                                     reading_ids,      s.ids,              s.weights};
    const PM::Matches matches = lpm_matches(s);
    const PM::OutlierWeights wl = s.weights.matrix().transpose();
    robicp::MinimizerResult step;
    PM::TransformationParameters Tl;
    Timed t{{}, [&] { step = mr->solve(pairs); }, {},
            [&] { Tl = ml->compute(s.lpm_reading, s.lpm_reference, wl, matches); }};
    std::tie(row.robicp_ms, row.lpm_ms) = alternate(t);
    const Eigen::Matrix4d diff = step.delta.matrix() - Tl.cast<double>();
    char buf[96];
    std::snprintf(buf, sizeof buf, "max |dT| %.2g", diff.cwiseAbs().maxCoeff());
    row.out = buf;
  } catch (const std::exception& e) {
    row.note = e.what();
  }
  return row;
}

Scene make_scene(const PointCloud& reading, const PointCloud& reference) {
  Scene s;
  s.reading = reading;
  s.reference = reference;
  apply_robicp("SurfaceNormalDataPointsFilter", {{"knn", "10"}}, s.reading);
  apply_robicp("SurfaceNormalDataPointsFilter", {{"knn", "10"}}, s.reference);
  s.lpm_reading = to_lpm(s.reading);
  s.lpm_reference = to_lpm(s.reference);
  const robicp::KdTree tree(s.reference.points);
  const auto n = s.reading.size();
  s.ids.resize(n);
  s.dists2.resize(n);
  s.errors.resize(n);
  for (robicp::Index j = 0; j < n; ++j) {
    tree.knn(s.reading.points.col(j).data(), 1, &s.ids[j], &s.dists2[j]);
    s.errors[j] = std::sqrt(s.dists2[j]);
  }
  s.weights.setOnes(n);
  robicp::OutlierState state;
  state.point_to_point = &s.errors;
  robicp::registries().outlier_filters.create("TrimmedDistOutlierFilter", {{"ratio", "0.75"}})
      ->apply(s.errors, state, s.weights);
  return s;
}

struct FilterCase {
  std::string name;
  Raw params;
  bool on_normals;  // on the scan with normals and descriptors (else the plain scan)
};

// The data filters of the suite's configs (icp_data/*.yaml) with their parameters, then the other data filters
// at their defaults.
const std::vector<FilterCase>& filter_cases() {
  static const std::vector<FilterCase> cases = {
      {"SurfaceNormalDataPointsFilter", {{"knn", "10"}}, false},
      {"SurfaceNormalDataPointsFilter", {{"knn", "10"}, {"keepDensities", "1"}}, false},
      {"SurfaceNormalDataPointsFilter",
       {{"knn", "12"}, {"epsilon", "1.33"}, {"keepNormals", "1"}, {"keepDensities", "1"}}, false},
      {"SurfaceNormalDataPointsFilter", {{"knn", "15"}}, false},
      {"SamplingSurfaceNormalDataPointsFilter", {{"knn", "10"}, {"ratio", "0.7"}, {"samplingMethod", "0"}}, false},
      {"SamplingSurfaceNormalDataPointsFilter",
       {{"knn", "10"}, {"ratio", "0.666666"}, {"samplingMethod", "1"}, {"averageExistingDescriptors", "0"}}, false},
      {"SamplingSurfaceNormalDataPointsFilter",
       {{"knn", "10"}, {"ratio", "0.666666"}, {"samplingMethod", "1"}, {"averageExistingDescriptors", "1"}}, false},
      {"RandomSamplingDataPointsFilter", {{"prob", "0.5"}}, false},
      {"RandomSamplingDataPointsFilter", {{"prob", "0.05"}}, false},
      {"MinDistDataPointsFilter", {{"minDist", "1"}}, false},
      {"MaxDistDataPointsFilter", {{"maxDist", "200"}}, false},
      {"BoundingBoxDataPointsFilter", {{"xMin", "0.2"}}, false},
      {"MaxDensityDataPointsFilter", {{"maxDensity", "0.3"}}, true},
      {"MaxQuantileOnAxisDataPointsFilter", {{"ratio", "0.72"}}, false},
      {"MaxPointCountDataPointsFilter", {{"maxCount", "500"}}, false},
      {"FixStepSamplingDataPointsFilter", {{"startStep", "10"}, {"endStep", "10"}, {"stepMult", "1"}}, false},
      {"DistanceLimitDataPointsFilter", {{"dist", "200"}, {"removeInside", "0"}}, false},
      {"RemoveNaNDataPointsFilter", {}, false},
      {"ObservationDirectionDataPointsFilter", {{"x", "1"}, {"y", "2"}, {"z", "3"}}, false},
      {"ObservationDirectionDataPointsFilter", {}, false},
      {"OrientNormalsDataPointsFilter", {{"towardCenter", "1"}}, true},
      {"ShadowDataPointsFilter", {{"eps", "0.00001"}}, true},
      {"SimpleSensorNoiseDataPointsFilter", {{"gain", "2"}}, true},
      {"IdentityDataPointsFilter", {}, false},
      {"VoxelGridDataPointsFilter", {}, false},
      {"OctreeGridDataPointsFilter", {}, false},
      {"NormalSpaceDataPointsFilter", {}, true},
      {"CovarianceSamplingDataPointsFilter", {}, true},
      {"IncidenceAngleDataPointsFilter", {}, true},
      // No default descriptor to cut or add: the smallest parameters that run.
      {"CutAtDescriptorThresholdDataPointsFilter", {{"descName", "densities"}, {"threshold", "100"}}, true},
      {"AddDescriptorDataPointsFilter",
       {{"descriptorName", "tag"}, {"descriptorDimension", "1"}, {"descriptorValues", "[1]"}}, true},
      {"RemoveSensorBiasDataPointsFilter", {}, true},
      {"ElipsoidsDataPointsFilter", {}, false},
      {"GestaltDataPointsFilter", {}, false},
      {"SaliencyDataPointsFilter", {}, false},
      {"SpectralDecompositionDataPointsFilter", {}, false},
      {"SphericalityDataPointsFilter", {}, true},
      {"AngleLimitDataPointsFilter", {}, false},
  };
  return cases;
}

void print_table(const std::vector<Row>& rows) {
  std::printf("| module | parameters | robicp ms | libpointmatcher ms | ratio (lpm / robicp) | out (robicp / lpm) |\n");
  std::printf("|---|---|---:|---:|---:|---|\n");
  for (const Row& r : rows) {
    if (!r.note.empty()) {
      std::printf("| %s | %s | - | - | - | not run: %s |\n", r.module.c_str(), r.params.c_str(), r.note.c_str());
      continue;
    }
    std::printf("| %s | %s | %.4f | %.4f | %.2f | %s |\n", r.module.c_str(), r.params.c_str(), r.robicp_ms, r.lpm_ms,
                r.lpm_ms / r.robicp_ms, r.out.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = ROBICP_DATA_DIR "/libpointmatcher";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--data") dir = argv[i + 1];
    else if (a == "--reps") g_reps = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::string ref_path = dir + "/outdoor-cloud.00000.vtk", read_path = dir + "/outdoor-cloud.00001.vtk";
  const PointCloud reference = robicp::read_cloud(ref_path), reading = robicp::read_cloud(read_path);
  const PM::DataPoints lpm_reference = PM::DataPoints::load(ref_path);
  // The plain scan with normals: SurfaceNormal knn 10 (normals, densities, eigenvalues and vectors),
  // ObservationDirection and IncidenceAngle, computed once by robicp and given to both.
  PointCloud rich = reference;
  apply_robicp("SurfaceNormalDataPointsFilter",
               {{"knn", "10"}, {"keepDensities", "1"}, {"keepEigenValues", "1"}, {"keepEigenVectors", "1"}}, rich);
  apply_robicp("ObservationDirectionDataPointsFilter", {}, rich);
  apply_robicp("IncidenceAngleDataPointsFilter", {}, rich);
  const PM::DataPoints lpm_rich = to_lpm(rich);
  std::fprintf(stderr, "clouds: %ld / %u points (robicp / libpointmatcher load), %d runs each\n",
               static_cast<long>(reference.size()), lpm_reference.getNbPoints(), g_reps);

  std::vector<Row> rows;
  for (const FilterCase& c : filter_cases()) {
    rows.push_back(c.on_normals ? bench_filter(c.name, c.params, rich, lpm_rich, "scan with normals")
                                : bench_filter(c.name, c.params, reference, lpm_reference, ""));
    std::fprintf(stderr, "%s done\n", c.name.c_str());
  }
  const Scene s = make_scene(reading, reference);
  for (Row& r : bench_matching(s)) rows.push_back(r);
  rows.push_back(bench_outlier("TrimmedDistOutlierFilter", {{"ratio", "0.75"}}, s));
  rows.push_back(bench_outlier("RobustOutlierFilter", {{"robustFct", "cauchy"}, {"scaleEstimator", "mad"}}, s));
  rows.push_back(bench_outlier("SurfaceNormalOutlierFilter", {}, s));
  rows.push_back(bench_minimizer("PointToPointErrorMinimizer", s));
  rows.push_back(bench_minimizer("PointToPlaneErrorMinimizer", s));
  print_table(rows);
  return 0;
}
