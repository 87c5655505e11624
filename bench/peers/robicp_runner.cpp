// robicp in two variants per filter family: the paper's pipeline (Table II) with the filter at its Table III
// "All" parameter, built exactly as study/src/runner.cpp make_icps does; and the same pipeline matched to
// what the peers do, wherever robicp has the option (see RobicpRunner in peers.hpp).
#include <algorithm>
#include <chrono>
#include <map>
#include <cstdio>
#include <stdexcept>

#include "peers.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"

namespace peers {

using robicp::Icp;

struct RobicpRunner::Impl {
  std::vector<std::unique_ptr<Icp>> icps;  // one per method, same filters and minimizer apart from the outliers
  std::shared_ptr<const robicp::Reference> paper_reference, matched_reference;  // the same points
  size_t matched_icp = 0;                                                        // an icp of a matched row
};

namespace {
// (family, Table III name, "All" parameter). Median (trim 0.5) is not in Table III: it matches PCL's
// median-distance rejector.
struct PaperChoice {
  const char* family;
  const char* name;
  double parameter;
};
const PaperChoice kChoices[] = {
    {"L2", "L2", 1.0},          {"L1", "L1", 1.0},           {"Huber", "Huber MAD", 0.33},
    {"Cauchy", "Cauchy", 0.20}, {"GM", "GM MAD", 4.52},      {"Tukey", "Tukey MAD", 3.18},
    {"Max. Dist.", "Max. Dist.", 0.40}, {"Trim", "Trim", 0.68}, {"Var. Trim.", "Var. Trim.", 1.91},
    {"Median", "Median", 1.0},
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string describe(const robicp::PaperFilter& f, const char* name) {
  std::string s = name;
  if (!f.parameter.empty()) s += " " + f.parameter + "=" + f.params.at(f.parameter);
  return s;
}

// The checkers a matched row can stop on: the 40 iterations, and either the steps PCL gets (its epsilons;
// the paper rows keep the paper's 1 mm / 1 mrad) or Open3D's ICPConvergenceCriteria defaults.
struct Stops {
  std::shared_ptr<const robicp::TransformationChecker> counter, steps, open3d;
};
Stops make_stops(const PeerSettings& s) {
  const auto make = [](const char* name, const std::map<std::string, std::string>& values) {
    return std::shared_ptr<const robicp::TransformationChecker>(robicp::registries().checkers.create(name, values));
  };
  return {make("CounterTransformationChecker", {{"maxIterationCount", number(s.max_iterations)}}),
          make("DifferentialTransformationChecker", {{"minDiffTransErr", number(s.min_diff_translation)},
                                                     {"minDiffRotErr", number(s.min_diff_rotation)},
                                                     {"smoothLength", "3"}}),
          make("ErrorChangeTransformationChecker", {{"maxFitnessChange", "1e-6"}, {"maxRmseChange", "1e-6"}})};
}

// With --matched-stop peers: Open3D's stop where robicp runs Open3D's algorithm (a fixed scale or none in a
// family Open3D has: L2, L1, Cauchy, Max. Dist.). The MAD rows differ from Open3D's kernels anyway; under
// Open3D's stop they ran 28-40 iterations for -2 to +30 mm (docs/peers.md), so they keep the steps.
bool stops_like_open3d(const PeerSettings& s, const std::string& family, const robicp::PaperFilter& f) {
  if (s.matched_stop != PeerSettings::Stop::Peers) return s.matched_stop == PeerSettings::Stop::Open3d;
  const bool fixed_scale = !f.params.count("scaleEstimator") || f.params.at("scaleEstimator") == "none";
  const std::vector<std::string> o3d = open3d_families();
  return fixed_scale && std::find(o3d.begin(), o3d.end(), family) != o3d.end();
}

}  // namespace

RobicpRunner::RobicpRunner(const PeerSettings& settings) : impl_(std::make_unique<Impl>()) {
  const robicp::Pipeline paper = robicp::default_pipeline();
  robicp::Pipeline matched = paper;
  matched.matcher.knn = 1;  // the peers' one nearest neighbour
  matched.matcher.max_dist = static_cast<float>(settings.max_correspondence);
  // The peers estimate normals on the points they are given (the reference after MaxDensity); the paper's
  // normals come from the reference before it, a narrower neighbourhood where MaxDensity thinned. Estimated
  // again on the kept points, with the same 20 neighbours, the normals are the peers' (the paired errors of
  // the same algorithms differed systematically on the derived pairs before: docs/peers.md).
  matched.reference_filters.push_back(robicp::registries().data_filters.create(
      "SurfaceNormalDataPointsFilter", {{"knn", std::to_string(settings.normals_knn)}, {"keepNormals", "1"}}));
  const Stops stops = make_stops(settings);
  char gate[48];
  std::snprintf(gate, sizeof gate, "knn 1, maxDist %.2f m", settings.max_correspondence);

  for (const PaperChoice& c : kChoices) {
    robicp::PaperFilter f = robicp::paper_filter(c.name, c.parameter);
    robicp::Pipeline p = paper;
    p.outlier_filters = {robicp::registries().outlier_filters.create(f.module, f.params)};
    impl_->icps.push_back(std::make_unique<Icp>(std::move(p)));
    methods_.push_back({c.family, "robicp", describe(f, c.name) + ", knn 3, point-to-plane", Variant::Paper});

    // Open3D's kernels weigh point-to-plane residuals; PCL's rejectors (and robicp's hard filters) use
    // point-to-point distances either way. The MAD scale comes from the point-to-point distances until the
    // first convergence, then from the residuals (coarseToFine; no change for the fixed-scale L1 and Cauchy).
    const bool robust = f.module == "RobustOutlierFilter";
    if (robust) {
      f.params["distanceType"] = "point2plane";
      f.params["scaleDistance"] = "coarseToFine";
    }
    p = matched;
    const bool like_open3d = stops_like_open3d(settings, c.family, f);
    p.checkers = {stops.counter, like_open3d ? stops.open3d : stops.steps};
    p.outlier_filters = {robicp::registries().outlier_filters.create(f.module, f.params)};
    // The label says what runs: coarseToFine only where the filter refines (not L1 or fixed-scale Cauchy).
    const char* weights = !robust ? ", " : p.outlier_filters[0]->refines() ? " point2plane coarseToFine, " : " point2plane, ";
    impl_->matched_icp = impl_->icps.size();
    impl_->icps.push_back(std::make_unique<Icp>(std::move(p)));
    methods_.push_back({c.family, "robicp", describe(f, c.name) + weights + gate + ", point-to-plane" +
                        (like_open3d ? ", Open3D's stop" : ", stop on steps"), Variant::Matched});
  }
  for (const auto& icp : impl_->icps) icp->set_threads(settings.threads);  // the same bits for any count
}

RobicpRunner::~RobicpRunner() = default;

robicp::Matrix3Xf RobicpRunner::set_reference(const robicp::PointCloud& reference, std::uint64_t seed) {
  // Same filters and seed up to MaxDensity: the same points; the matched rows' normals estimated on them.
  impl_->paper_reference = impl_->icps[0]->prepare_reference(reference, seed);
  impl_->matched_reference = impl_->icps[impl_->matched_icp]->prepare_reference(reference, seed);
  const robicp::Reference& r = *impl_->paper_reference;
  if (!(r.cloud.points == impl_->matched_reference->cloud.points))
    throw std::runtime_error("robicp paper and matched references differ in their points");
  return r.cloud.points.colwise() + r.origin.cast<float>();  // undo the centring
}

const robicp::Matrix3Xf& RobicpRunner::reference_normals() const { return impl_->matched_reference->cloud.normals; }

robicp::PointCloud RobicpRunner::filter_reading(const robicp::PointCloud& reading, std::uint64_t seed,
                                                double* seconds) const {
  return impl_->icps[0]->filter_reading(reading, seed, seconds);
}

Outcome RobicpRunner::align(size_t method, const robicp::PointCloud& filtered_reading,
                            const Eigen::Isometry3d& initial) const {
  const auto t0 = std::chrono::steady_clock::now();
  const bool matched = methods_.at(method).variant == Variant::Matched;
  const robicp::Reference& ref = matched ? *impl_->matched_reference : *impl_->paper_reference;
  const robicp::Result r = impl_->icps[method]->align(filtered_reading, ref, initial);
  const auto t1 = std::chrono::steady_clock::now();
  return {r.transform, std::chrono::duration<double>(t1 - t0).count(), r.iterations};
}

}  // namespace peers
