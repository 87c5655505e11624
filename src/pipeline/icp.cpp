#include "robicp/pipeline/icp.hpp"

#include <chrono>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "robicp/error.hpp"
#include "robicp/matching/tracked_knn.hpp"
#include "robicp/util/memory.hpp"

namespace robicp {

namespace {
constexpr int kMaxKnn = 64;  // matches per point (TrackedKnn's bound)
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Centroid of the finite points (zero if none): one NaN must not turn every centred point into NaN.
Eigen::Vector3d finite_centroid(const Matrix3Xf& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Index n = 0;
  for (Index i = 0; i < points.cols(); ++i) {
    if (!points.col(i).allFinite()) continue;
    sum += points.col(i).cast<double>();
    ++n;
  }
  return n > 0 ? Eigen::Vector3d(sum / static_cast<double>(n)) : Eigen::Vector3d::Zero();
}

void run_filters(const DataFilterChain& filters, PointCloud& cloud, std::uint64_t seed) {
  Rng rng(seed);
  apply_filters(filters, cloud, rng);
}

// Buffers of one registration, sized once so the loop does not allocate.
struct Workspace {
  Matrix3Xf moved;                 // reading with the current estimate applied
  std::vector<int> reading_ids, reference_ids;  // valid pairs
  Eigen::ArrayXf p2p, p2plane, weights;         // per valid pair
  std::vector<OutlierState> outlier_states;
  std::vector<CheckerState> checker_states;
};

// Stage 2: the k nearest reference points of every moved reading point (knn, updated), as pairs within maxDist.
void collect_pairs(const TrackedKnn& knn, Workspace& ws) {
  const size_t most = static_cast<size_t>(ws.moved.cols()) * static_cast<size_t>(knn.k());
  ws.reading_ids.resize(most);
  ws.reference_ids.resize(most);
  size_t m = 0;
  for (Index i = 0; i < ws.moved.cols(); ++i) {
    const int* ids = knn.ids(i);
    for (int j = 0; j < knn.k(); ++j) {  // written always, kept if valid: no branch to mispredict
      ws.reading_ids[m] = static_cast<int>(i);
      ws.reference_ids[m] = ids[j];
      m += ids[j] >= 0;
    }
  }
  ws.reading_ids.resize(m);
  ws.reference_ids.resize(m);
}

// x <- sqrt(x), 4 at a time where SSE2 is: exactly rounded as std::sqrt (Eigen's fast-math sqrt is not).
void sqrt_in_place(Eigen::ArrayXf& x) {
  Index i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= x.size(); i += 4) _mm_storeu_ps(x.data() + i, _mm_sqrt_ps(_mm_loadu_ps(x.data() + i)));
#endif
  for (; i < x.size(); ++i) x[i] = std::sqrt(x[i]);
}

// Errors of the valid pairs: point-to-point always, point-to-plane when a filter asks for it.
void compute_errors(const Reference& ref, bool point_to_plane, Workspace& ws) {
  const Index m = static_cast<Index>(ws.reading_ids.size());
  ws.p2p.resize(m);
  if (point_to_plane) ws.p2plane.resize(m);
  for (Index j = 0; j < m; ++j) {
    const Eigen::Vector3f d = ws.moved.col(ws.reading_ids[j]) - ref.cloud.points.col(ws.reference_ids[j]);
    ws.p2p[j] = d.squaredNorm();
    if (point_to_plane) ws.p2plane[j] = std::abs(ref.cloud.normals.col(ws.reference_ids[j]).dot(d));
  }
  sqrt_in_place(ws.p2p);  // d.norm(), in SIMD: one square root at a time was 40 % of this loop (study)
}

// What the weights say in one pass: how many exceed FLT_MIN, whether one is positive, whether all are finite.
struct WeightSummary {
  Index kept = 0;
  bool any_positive = false, finite = true;
};
WeightSummary summarize(const Eigen::ArrayXf& w) {
  WeightSummary s;
  for (Index i = 0; i < w.size(); ++i) {
    s.kept += w[i] > std::numeric_limits<float>::min();
    s.any_positive |= w[i] > 0;
    s.finite &= std::isfinite(w[i]);
  }
  return s;
}

// `capped`: some checker said MaxIterations or Failed (a Converged of the same iteration outranks it).
CheckStatus run_checkers(const std::vector<std::shared_ptr<const TransformationChecker>>& checkers,
                         const Eigen::Isometry3d& prev, const Eigen::Isometry3d& cur, Workspace& ws,
                         std::string& message, bool& capped) {
  CheckStatus out = CheckStatus::Continue;
  capped = false;
  for (size_t c = 0; c < checkers.size(); ++c) {
    CheckerState& st = ws.checker_states[c];
    ++st.iteration;
    const CheckStatus s = checkers[c]->check(prev, cur, st);
    if (s == CheckStatus::Continue) continue;
    capped |= s != CheckStatus::Converged;
    // Failed beats Converged beats MaxIterations.
    const auto rank = [](CheckStatus x) { return x == CheckStatus::Failed ? 3 : x == CheckStatus::Converged ? 2 : 1; };
    if (out == CheckStatus::Continue || rank(s) > rank(out)) {
      out = s;
      message = checkers[c]->name() + (st.message.empty() ? "" : ": " + st.message);
    }
  }
  return out;
}

// Coarse-to-fine filters switch once, at the first convergence; the convergence test then starts over
// (the iteration counts go on). Returns whether any filter switched.
bool refine_filters(const std::vector<std::shared_ptr<const OutlierFilter>>& filters, Workspace& ws) {
  bool any = false;
  for (size_t f = 0; f < filters.size(); ++f) {
    OutlierState& st = ws.outlier_states[f];
    if (!filters[f]->refines() || st.refined) continue;
    st.refined = true;
    st.scale = std::numeric_limits<double>::quiet_NaN();  // estimated afresh from the residuals
    any = true;
  }
  if (any)
    for (CheckerState& c : ws.checker_states) {
      c.deltas.clear();
      c.last_statistics.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  return any;
}
}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::Converged: return "converged";
    case Status::MaxIterations: return "max-iterations";
    case Status::Failed: return "failed";
  }
  return "?";
}

Icp::Icp(Pipeline pipeline) : pipeline_(std::move(pipeline)) {
  if (!pipeline_.minimizer) throw ConfigError("pipeline has no error minimizer");
  if (pipeline_.matcher.knn < 1 || pipeline_.matcher.knn > kMaxKnn)
    throw ConfigError("KDTreeMatcher: knn must be in [1, " + std::to_string(kMaxKnn) + "]");
  if (pipeline_.checkers.empty()) throw ConfigError("pipeline has no transformation checker: it would never stop");
  for (const auto& f : pipeline_.outlier_filters)
    needs_point_to_plane_ |= f->distance_type() == DistanceType::PointToPlane;
  for (const auto& c : pipeline_.checkers) needs_match_statistics_ |= c->uses_match_statistics();
}

std::shared_ptr<const Reference> Icp::prepare_reference(PointCloud cloud, std::uint64_t seed) const {
  const auto t0 = Clock::now();
  run_filters(pipeline_.reference_filters, cloud, seed);
  const double filter_seconds = since(t0);
  auto ref = std::const_pointer_cast<Reference>(index_reference(std::move(cloud)));
  ref->filter_seconds = filter_seconds;
  return ref;
}

std::shared_ptr<const Reference> Icp::index_reference(PointCloud cloud) const {
  if (cloud.empty()) throw Error("the reference is empty after its data filters");
  if ((pipeline_.minimizer->needs_reference_normals() || needs_point_to_plane_) && !cloud.has_normals())
    throw Error(pipeline_.minimizer->name() +
                " needs reference normals: add SurfaceNormalDataPointsFilter to referenceDataPointsFilters");
  // The centred copy and the kd-tree (sorted copy, ids both ways, nodes).
  require_memory(64 * static_cast<std::uint64_t>(cloud.size()), "the kd-tree of a reference of " + std::to_string(cloud.size()) + " points", kSubsampleAdvice);
  auto ref = std::make_shared<Reference>();
  ref->origin = finite_centroid(cloud.points);
  // Subtracted in double: a float origin far from zero would be off by up to its ulp (6 cm at 1e6 m).
  cloud.points = (cloud.points.cast<double>().colwise() - ref->origin).cast<float>();
  const auto t0 = Clock::now();
  ref->tree = std::make_unique<KdTree>(cloud.points, pipeline_.matcher.leaf_size);
  ref->kdtree_seconds = since(t0);
  ref->cloud = std::move(cloud);
  return ref;
}

PointCloud Icp::filter_reading(PointCloud reading, std::uint64_t seed, double* seconds) const {
  const auto t0 = Clock::now();
  run_filters(pipeline_.reading_filters, reading, seed);
  if (seconds) *seconds = since(t0);
  return reading;
}

namespace {
// The transform acting on centred points: the reading is centred on the reference's origin (in double) and T
// maps centred reading to centred reference, so float rotations act on small coordinates and the checkers see
// the motion at the clouds, not at a far origin.
Eigen::Isometry3d centred(const Eigen::Isometry3d& T, const Reference& ref) {
  const Eigen::Isometry3d centre(Eigen::Translation3d(ref.origin));
  return centre.inverse() * T * centre;
}

// `local` moved by T in float (the same rounding for match_start and align).
void move(const Eigen::Isometry3d& T, const Matrix3Xf& local, Matrix3Xf& moved) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  moved.noalias() = R * local;
  moved.colwise() += t;
}
}  // namespace

std::shared_ptr<const StartMatches> Icp::match_start(const PointCloud& reading, const Reference& ref,
                                                     const Eigen::Isometry3d& initial) const {
  return make_start(reading, ref, initial);
}

std::shared_ptr<StartMatches> Icp::make_start(const PointCloud& reading, const Reference& ref,
                                              const Eigen::Isometry3d& initial) const {
  const auto t0 = Clock::now();
  const int k = pipeline_.matcher.knn;
  // Per reading point: centred and moved copies, tracked neighbours, k pairs with ids, errors and weights.
  require_memory((64 + 48 * static_cast<std::uint64_t>(k)) * static_cast<std::uint64_t>(reading.size()),
                 "registering a reading of " + std::to_string(reading.size()) + " points", kSubsampleAdvice);
  auto s = std::make_shared<StartMatches>(*ref.tree, k, pipeline_.matcher.max_dist);
  s->reference = &ref;
  s->reading_points = reading.size();
  s->initial = initial.matrix();
  s->matcher = pipeline_.matcher;
  // Points in spatial order: the kNN searches consecutive ones together (TrackedKnn).
  const std::vector<Index> order = spatial_order(reading.points);
  s->local.resize(3, reading.size());
  for (Index j = 0; j < reading.size(); ++j)
    s->local.col(j) = (reading.points.col(order[static_cast<size_t>(j)]).cast<double>() - ref.origin).cast<float>();
  Matrix3Xf moved;
  move(centred(initial, ref), s->local, moved);
  s->knn.update(moved);
  s->seconds = since(t0);
  return s;
}

Result Icp::align(const PointCloud& reading, const Reference& ref, const Eigen::Isometry3d& initial,
                  const StartMatches* start) const {
  const auto t_start = Clock::now();
  Result r;
  r.reading_points = reading.size();
  r.reference_points = ref.cloud.size();
  r.transform = initial;
  if (reading.empty()) {
    r.message = "the reading is empty after its data filters";
    return r;
  }
  std::shared_ptr<StartMatches> own;
  if (start == nullptr) {
    own = make_start(reading, ref, initial);
    start = own.get();
    r.times.matching += start->seconds;
    r.knn_searches += start->knn.searched();
  } else if (start->reference != &ref || start->reading_points != reading.size() ||
             start->initial != initial.matrix() || start->matcher.knn != pipeline_.matcher.knn ||
             !(start->matcher.max_dist == pipeline_.matcher.max_dist)) {
    throw Error("align: the start matches were computed for another reading, reference, start or matcher");
  }
  const int k = pipeline_.matcher.knn;
  const Eigen::Isometry3d centre(Eigen::Translation3d(ref.origin));
  Eigen::Isometry3d T = centred(initial, ref);

  Workspace ws;
  const size_t n = static_cast<size_t>(reading.size());
  TrackedKnn knn = own ? std::move(own->knn) : start->knn;  // a shared start is copied, an own one taken
  ws.reading_ids.reserve(n * k);
  ws.reference_ids.reserve(n * k);
  ws.outlier_states.assign(pipeline_.outlier_filters.size(), OutlierState{});
  for (OutlierState& st : ws.outlier_states) st.point_to_point = &ws.p2p;  // the array, refilled per iteration
  ws.checker_states.assign(pipeline_.checkers.size(), CheckerState{});
  for (auto& s : ws.checker_states) s.initial = T;

  const Matrix3Xf* normals = ref.cloud.has_normals() ? &ref.cloud.normals : nullptr;
  for (int it = 0;; ++it) {
    auto t0 = Clock::now();
    move(T, start->local, ws.moved);
    if (it > 0) {  // the start's matches are the first iteration's
      knn.update(ws.moved);
      r.knn_searches += knn.searched();
    }
    collect_pairs(knn, ws);
    r.times.matching += since(t0);
    if (ws.reading_ids.empty()) {
      r.status = Status::Failed;
      r.message = "no reading point has a reference neighbour within maxDist";
      break;
    }

    t0 = Clock::now();
    compute_errors(ref, needs_point_to_plane_ && normals, ws);
    if (needs_match_statistics_) {  // ErrorChange: Open3D's fitness and inlier RMSE of this iteration's matches
      const double fitness = static_cast<double>(ws.p2p.size()) / static_cast<double>(n * static_cast<size_t>(k));
      const double rmse = std::sqrt(ws.p2p.cast<double>().square().mean());
      for (CheckerState& c : ws.checker_states) {
        c.fitness = fitness;
        c.rmse = rmse;
      }
    }
    ws.weights.setOnes(ws.p2p.size());
    for (size_t f = 0; f < pipeline_.outlier_filters.size(); ++f) {
      const auto& filter = *pipeline_.outlier_filters[f];
      const bool plane = filter.distance_type() == DistanceType::PointToPlane;
      ws.outlier_states[f].iteration = it;
      filter.apply(plane ? ws.p2plane : ws.p2p, ws.outlier_states[f], ws.weights);
    }
    // Robust filters floor rejected weights at FLT_MIN, as libpointmatcher does, so that a filter rejecting
    // everything degrades to L2 (paper, Results); the ratio counts those as rejected.
    const WeightSummary w = summarize(ws.weights);
    r.inlier_ratio = static_cast<double>(w.kept) / static_cast<double>(ws.weights.size());
    r.times.outliers += since(t0);
    if (!w.any_positive || !w.finite) {
      r.status = Status::Failed;
      r.message = w.finite ? "every match was rejected by the outlier filters" : "an outlier filter gave a non-finite weight";
      break;
    }

    t0 = Clock::now();
    const MatchedPairs pairs{ws.moved, ref.cloud.points, normals, ws.reading_ids, ws.reference_ids, ws.weights};
    MinimizerResult step;
    try {
      step = pipeline_.minimizer->solve(pairs);
    } catch (const Error& e) {  // e.g. non-finite points or normals
      r.status = Status::Failed;
      r.message = pipeline_.minimizer->name() + ": " + e.what();
      break;
    }
    r.times.minimization += since(t0);
    if (step.degenerate) {
      r.degenerate = true;
      r.message = step.degeneracy;
    }

    t0 = Clock::now();
    const Eigen::Isometry3d previous = T;
    T = step.delta * T;
    r.iterations = it + 1;
    std::string why;
    bool capped = false;
    const CheckStatus s = run_checkers(pipeline_.checkers, previous, T, ws, why, capped);
    r.times.checking += since(t0);
    if (!T.matrix().allFinite()) {
      r.status = Status::Failed;
      r.message = "the estimate became non-finite";
      T = previous;
      break;
    }
    if (s == CheckStatus::Continue) continue;
    if (s == CheckStatus::Converged && !capped && refine_filters(pipeline_.outlier_filters, ws)) {
      r.refined_at = it + 1;
      continue;
    }
    r.status = s == CheckStatus::Converged ? Status::Converged
               : s == CheckStatus::Failed  ? Status::Failed
                                           : Status::MaxIterations;
    if (!r.degenerate || s == CheckStatus::Failed) r.message = why;
    break;
  }
  r.transform = centre * T * centre.inverse();
  r.times.total = since(t_start);
  return r;
}

Result Icp::operator()(const PointCloud& reading, const PointCloud& reference, const Eigen::Isometry3d& initial,
                       std::uint64_t seed) const {
  const auto ref = prepare_reference(reference, derive_seed(seed, 1));
  double reading_seconds = 0;
  const PointCloud filtered = filter_reading(reading, derive_seed(seed, 2), &reading_seconds);
  Result r = align(filtered, *ref, initial);
  r.times.filter_reading = reading_seconds;
  r.times.filter_reference = ref->filter_seconds;
  r.times.kdtree = ref->kdtree_seconds;
  r.times.total += reading_seconds + ref->filter_seconds + ref->kdtree_seconds;
  return r;
}

}  // namespace robicp
