// The ICP pipeline: the references, readings and starts it prepares, and the loop of Icp::align.
#include "robicp/pipeline/icp.hpp"

#include <algorithm>
#include <cmath>

#include "prepared_start.hpp"
#include "registration.hpp"
#include "robicp/error.hpp"
#include "robicp/util/memory.hpp"
#include "util/descriptors.hpp"
#include "util/parallel.hpp"

namespace robicp {

namespace {
constexpr int kMaxKnn = 64;  // matches per point (TrackedKnn's bound)

void run_filters(const DataFilterChain& filters, PointCloud& cloud, std::uint64_t seed) {
  Rng rng(seed);
  apply_filters(filters, cloud, rng);
}

// What the outlier filters read of the pairs, over all of them (the loop gathers the reading's in its order).
MatchNeeds all_match_needs(const Pipeline& p) {
  MatchNeeds all;
  for (const auto& f : p.outlier_filters) {
    const MatchNeeds n = f->match_needs();
    all.reading_normals |= n.reading_normals;
    all.reference_normals |= n.reference_normals;
    all.reading_descriptors.insert(all.reading_descriptors.end(), n.reading_descriptors.begin(),
                                   n.reading_descriptors.end());
    all.reference_descriptors.insert(all.reference_descriptors.end(), n.reference_descriptors.begin(),
                                     n.reference_descriptors.end());
  }
  return all;
}

// Throws the require_normals / require_descriptor error of the first outlier filter that reads what `cloud`
// (the reading if `reading`, else the reference) does not carry.
void require_match_needs(const Pipeline& p, const PointCloud& cloud, bool reading) {
  for (const auto& f : p.outlier_filters) {
    const MatchNeeds n = f->match_needs();
    const std::string user = f->name() + (reading ? " on the reading" : " on the reference");
    if (reading ? n.reading_normals : n.reference_normals) require_normals(cloud, user);
    for (const MatchNeeds::Descriptor& d : reading ? n.reading_descriptors : n.reference_descriptors)
      require_descriptor(cloud, d.name, user, d.rows);
  }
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
    throw ConfigError(std::string(matcher_name(pipeline_.matcher.kind)) + ": knn must be in [1, " +
                      std::to_string(kMaxKnn) + "]");
  if (pipeline_.checkers.empty()) throw ConfigError("pipeline has no transformation checker: it would never stop");
  for (const auto& f : pipeline_.outlier_filters)
    needs_point_to_plane_ |= f->distance_type() == DistanceType::PointToPlane;
  for (const auto& c : pipeline_.checkers) needs_match_statistics_ |= c->uses_match_statistics();
  match_needs_ = all_match_needs(pipeline_);
}

std::shared_ptr<const Reference> Icp::prepare_reference(PointCloud cloud, std::uint64_t seed) const {
  const ThreadBudget budget(threads_);
  const auto t0 = Clock::now();
  run_filters(pipeline_.reference_filters, cloud, seed);
  const double filter_seconds = since(t0);
  auto ref = std::const_pointer_cast<Reference>(index_reference(std::move(cloud)));
  ref->filter_seconds = filter_seconds;
  return ref;
}

void Icp::require_reference_normals(const PointCloud& reference) const {
  if ((pipeline_.minimizer->needs_reference_normals() || needs_point_to_plane_) && !reference.has_normals())
    throw Error(pipeline_.minimizer->name() +
                " needs reference normals: add SurfaceNormalDataPointsFilter to referenceDataPointsFilters");
}

std::shared_ptr<const Reference> Icp::index_reference(PointCloud cloud) const {
  if (cloud.empty()) throw Error("the reference is empty after its data filters");
  require_reference_normals(cloud);
  require_match_needs(pipeline_, cloud, false);
  // The centred copy and the kd-tree (sorted copy, ids both ways, nodes).
  require_memory(64 * static_cast<std::uint64_t>(cloud.size()), "the kd-tree of a reference of " + std::to_string(cloud.size()) + " points", kSubsampleAdvice);
  auto ref = std::make_shared<Reference>();
  ref->origin = finite_centroid(cloud.points);
  cloud.points = centred_on(cloud.points, ref->origin);
  const auto t0 = Clock::now();
  ref->search = std::make_shared<const KdTree>(cloud.points, pipeline_.matcher.leaf_size);
  ref->kdtree_seconds = since(t0);
  ref->cloud = std::move(cloud);
  return ref;
}

std::shared_ptr<const Reference> Icp::reference_of(PointCloud centred, const Eigen::Vector3d& origin,
                                                   std::shared_ptr<const NeighbourSearch> search) const {
  if (centred.empty()) throw Error("the reference is empty after its data filters");
  if (!search || search->size() != centred.size())
    throw Error("reference_of: the search has " + std::to_string(search ? search->size() : 0) +
                " points, the reference " + std::to_string(centred.size()));
  require_reference_normals(centred);
  require_match_needs(pipeline_, centred, false);
  auto ref = std::make_shared<Reference>();
  ref->cloud = std::move(centred);
  ref->origin = origin;
  ref->search = std::move(search);
  return ref;
}

PointCloud Icp::filter_reading(PointCloud reading, std::uint64_t seed, double* seconds) const {
  const ThreadBudget budget(threads_);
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
// The rigid part of q = o + T (scale (p - o)), the centred map uncentred: C T Translation(-scale o).
Eigen::Isometry3d uncentred(const Eigen::Isometry3d& T, double scale, const Reference& ref) {
  const Eigen::Isometry3d centre(Eigen::Translation3d(ref.origin));
  if (scale == 1) return centre * T * centre.inverse();
  return centre * T * Eigen::Translation3d(-scale * ref.origin);
}

// A left perturbation exp(omega, t) in the centred frame is exp(omega, t + o x omega) in the reference's.
Matrix6d uncentred(const Matrix6d& covariance, const Reference& ref) {
  Matrix6d A = Matrix6d::Identity();
  A.block<3, 3>(3, 0) << 0, -ref.origin.z(), ref.origin.y(), ref.origin.z(), 0, -ref.origin.x(), -ref.origin.y(),
      ref.origin.x(), 0;
  const Matrix6d C = A * covariance * A.transpose();
  return 0.5 * (C + C.transpose());  // exactly symmetric
}

// T <- step o T for maps p -> T (s p): after the step p -> D (s_d p), the rotation is R_d R, the translation
// s_d R_d t + t_d and the scale s_d s.
void compose(const MinimizerResult& step, Eigen::Isometry3d& T, double& scale) {
  if (step.scale != 1) {
    T.translation() *= step.scale;
    scale *= step.scale;
  }
  T = step.delta * T;
}

void check_start(const PreparedStart& start, const PointCloud& reading, const Reference& ref,
                 const Eigen::Isometry3d& initial, const MatcherOptions& matcher) {
  if (start.reference != &ref || start.reading_points != reading.size() || start.initial != initial.matrix() ||
      start.matcher.kind != matcher.kind || start.matcher.knn != matcher.knn ||
      !(start.matcher.max_dist == matcher.max_dist) || start.matcher.max_dist_field != matcher.max_dist_field)
    throw Error("align: the start was prepared for another reading, reference, start or matcher");
}

// KDTreeVarDistMatcher's squared own distance of each reading point, in loop order (libnabo squares it too).
Eigen::ArrayXf own_max_dist2(const PointCloud& reading, const std::string& field, const std::vector<Index>& order) {
  const Eigen::MatrixXf& own = require_descriptor(reading, field, "KDTreeVarDistMatcher (maxDistField)", 1);
  Eigen::ArrayXf d2(static_cast<Index>(order.size()));
  for (Index j = 0; j < d2.size(); ++j) {
    const float d = own(0, order[static_cast<size_t>(j)]);
    d2[j] = d * d;
  }
  return d2;
}

// What the observer is shown of an iteration: the estimate uncentred, the pairs in the reading's own order.
struct Estimate {
  int iteration;
  const Eigen::Isometry3d& T;  // centred
  double scale;
};
void show_iteration(const IterationObserver& observer, const Registration& reg, const PointCloud& reading,
                    const std::vector<Index>& order, const Reference& ref, const Estimate& e) {
  std::vector<int> reading_ids(reg.reading_ids().size());
  for (size_t j = 0; j < reading_ids.size(); ++j)
    reading_ids[j] = static_cast<int>(order[static_cast<size_t>(reg.reading_ids()[j])]);
  IterationView view;
  view.iteration = e.iteration;
  view.transform = uncentred(e.T, e.scale, ref);
  view.scale = e.scale;
  view.reading = &reading;
  view.reading_ids = &reading_ids;
  view.reference_ids = &reg.reference_ids();
  view.weights = &reg.weights();
  observer(view);
}

// Why the loop stopped, from the checkers' verdict (a degenerate minimization's message stays unless it failed).
void stop(const Verdict& v, Result& r) {
  r.status = v.status == CheckStatus::Converged ? Status::Converged
             : v.status == CheckStatus::Failed  ? Status::Failed
                                                : Status::MaxIterations;
  if (!r.degenerate || v.status == CheckStatus::Failed) r.message = v.why;
}
}  // namespace

Eigen::Matrix4d Result::matrix() const {
  Eigen::Matrix4d M = transform.matrix();
  M.topLeftCorner<3, 3>() *= scale;
  return M;
}

std::shared_ptr<const PreparedStart> Icp::prepare_start(const PointCloud& reading, const Reference& ref,
                                                        const Eigen::Isometry3d& initial) const {
  if (match_needs_.any()) require_match_needs(pipeline_, reading, true);  // before the loop, as align does
  return make_start(reading, ref, initial);
}

std::shared_ptr<PreparedStart> Icp::make_start(const PointCloud& reading, const Reference& ref,
                                               const Eigen::Isometry3d& initial, std::vector<Index> order) const {
  const auto t0 = Clock::now();
  const MatcherOptions& matcher = pipeline_.matcher;
  const int k = matcher.knn;
  // Per reading point: centred and moved copies, tracked neighbours, k pairs with ids, errors and weights.
  require_memory((64 + 48 * static_cast<std::uint64_t>(k)) * static_cast<std::uint64_t>(reading.size()),
                 "registering a reading of " + std::to_string(reading.size()) + " points", kSubsampleAdvice);
  // Points in spatial order: the kNN searches consecutive ones together (TrackedKnn).
  if (order.empty()) order = spatial_order(reading.points);
  Eigen::ArrayXf max_dist2;
  float max_dist = matcher.max_dist;
  if (matcher.kind == MatcherKind::KDTreeVarDist) {
    max_dist2 = own_max_dist2(reading, matcher.max_dist_field, order);
    // The search is bounded by the largest own distance, then each point keeps its matches within its own.
    float largest2 = 0;
    for (Index j = 0; j < max_dist2.size(); ++j) largest2 = std::max(largest2, max_dist2[j]);  // NaN: skipped
    max_dist = std::sqrt(largest2);
  }
  auto s = std::make_shared<PreparedStart>(*ref.search, k, max_dist);
  s->reference = &ref;
  s->reading_points = reading.size();
  s->initial = initial.matrix();
  s->matcher = matcher;
  s->local.resize(3, reading.size());
  for (Index j = 0; j < reading.size(); ++j)
    s->local.col(j) = (reading.points.col(order[static_cast<size_t>(j)]).cast<double>() - ref.origin).cast<float>();
  s->order = std::move(order);
  s->max_dist2 = std::move(max_dist2);
  Matrix3Xf moved;
  move_points(centred(initial, ref), s->local, moved);
  if (matcher.kind != MatcherKind::Null) s->knn.update(moved);
  s->seconds = since(t0);
  return s;
}

// The ICP loop (paper Fig. 1): match, weigh, minimize Eq. 3, check, until a checker stops it.
Result Icp::align(const PointCloud& reading, const Reference& ref, const Eigen::Isometry3d& initial,
                  const PreparedStart* start, const IterationObserver* observer) const {
  return align_in_order(reading, ref, initial, start, observer, {});
}

Result Icp::align_in_order(const PointCloud& reading, const Reference& ref, const Eigen::Isometry3d& initial,
                           const PreparedStart* start, const IterationObserver* observer,
                           std::vector<Index> order) const {
  const ThreadBudget budget(threads_);
  const auto t_start = Clock::now();
  Result r;
  r.reading_points = reading.size();
  r.reference_points = ref.cloud.size();
  r.transform = initial;
  if (reading.empty()) {
    r.message = "the reading is empty after its data filters";
    return r;
  }
  if (pipeline_.matcher.kind == MatcherKind::Null) {
    r.message = "NullMatcher matches no point: there is nothing to minimize";
    return r;
  }
  require_reference_normals(ref.cloud);  // a reference prepared by another pipeline may lack them
  if (match_needs_.any()) {
    require_match_needs(pipeline_, reading, true);
    require_match_needs(pipeline_, ref.cloud, false);
  }
  const std::shared_ptr<PreparedStart> own = start ? nullptr : make_start(reading, ref, initial, std::move(order));
  if (own) {
    r.times.matching += own->seconds;
    r.knn_searches += own->knn.searched();
  } else {
    check_start(*start, reading, ref, initial, pipeline_.matcher);
  }
  Eigen::Isometry3d T = centred(initial, ref);
  double scale = 1;
  MinimizerResult step;  // the last one
  Registration reg(pipeline_, {needs_point_to_plane_, needs_match_statistics_}, ref, own ? *own : *start,
                   own ? std::move(own->knn) : start->knn, T, r);  // a shared start is copied, an own one taken
  if (match_needs_.any()) reg.view_matches(reading, (own ? *own : *start).order, match_needs_);
  for (int it = 0;; ++it) {
    if (!reg.match(T, it, scale)) break;  // stage 2: the pairs m of Eq. 3, kNN within maxDist
    if (!reg.weigh(it)) break;            // stage 3: w(e_m) of Table I, e = |Tp - q| / s (Eq. 2, Sec. III-C)
    if (!reg.minimize(step)) break;       // stage 4: the weighted least squares of Eq. 3
    const Eigen::Isometry3d previous = T;
    const double previous_scale = scale;
    compose(step, T, scale);
    r.iterations = it + 1;
    const bool finite = T.matrix().allFinite();
    const Verdict v = reg.check(previous, T);  // transformation checking (Table II), on the rigid part
    if (!finite) scale = previous_scale;       // check() undid T
    if (observer) show_iteration(*observer, reg, reading, (own ? *own : *start).order, ref, {it, T, scale});
    if (v.status == CheckStatus::Continue) continue;
    if (v.status == CheckStatus::Converged && !v.capped && reg.refine()) {  // coarse to fine: s afresh (Sec. III-C)
      r.refined_at = it + 1;
      continue;
    }
    stop(v, r);
    break;
  }
  if (r.ok() && r.iterations > 0) {  // the pairs are still the last step's
    const std::optional<Matrix6d> c = reg.covariance(step);
    if (c) r.covariance = uncentred(*c, ref);
  }
  r.transform = uncentred(T, scale, ref);
  r.scale = scale;
  r.times.total = since(t_start);
  return r;
}

std::uint64_t Icp::reference_seed(std::uint64_t seed) { return derive_seed(seed, 1); }
std::uint64_t Icp::reading_seed(std::uint64_t seed) { return derive_seed(seed, 2); }

Result Icp::register_reading(const PointCloud& reading, const Reference& ref, const Eigen::Isometry3d& initial,
                             std::uint64_t seed, const IterationObserver* observer) const {
  double reading_seconds = 0;
  const PointCloud filtered = filter_reading(reading, reading_seed(seed), &reading_seconds);
  Result r = align(filtered, ref, initial, nullptr, observer);
  r.times.filter_reading = reading_seconds;
  r.times.total += reading_seconds;
  return r;
}

Result Icp::operator()(const PointCloud& reading, const PointCloud& reference, const Eigen::Isometry3d& initial,
                       std::uint64_t seed, const IterationObserver* observer) const {
  const ThreadBudget budget(threads_);
  const auto t0 = Clock::now();
  std::shared_ptr<const Reference> ref;
  PointCloud filtered;
  std::vector<Index> order;  // the loop's order of the reading, found while the reference's tree is built
  double reading_seconds = 0;
  // Stage 1 of the two clouds at once where there are two threads: independent, each with its own seed.
  parallel_chunks(2, [&](Index c) {
    if (c == 0) {
      ref = prepare_reference(reference, reference_seed(seed));
      return;
    }
    filtered = filter_reading(reading, reading_seed(seed), &reading_seconds);
    if (pipeline_.matcher.kind != MatcherKind::Null) order = spatial_order(filtered.points);
  });
  Result r = align_in_order(filtered, *ref, initial, nullptr, observer, std::move(order));
  r.times.filter_reading = reading_seconds;
  r.times.filter_reference = ref->filter_seconds;
  r.times.kdtree = ref->kdtree_seconds;
  r.times.total = since(t0);  // wall time: the filters' may overlap
  return r;
}

void Icp::set_threads(int threads) { threads_ = threads <= 0 ? hardware_threads() : threads; }

void Icp::set_max_distance(double max_dist) {
  if (!(max_dist > 0)) throw Error("matcher maxDist must be > 0, got " + std::to_string(max_dist));
  pipeline_.matcher.max_dist = static_cast<float>(max_dist);
}

}  // namespace robicp
