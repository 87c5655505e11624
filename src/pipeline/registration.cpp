// The stages of one ICP iteration: match, weigh, minimize, check (and refine, for coarse-to-fine filters).
#include "registration.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "robicp/error.hpp"
#include "util/parallel.hpp"

namespace robicp {

namespace {
// x[0, n) <- sqrt, 4 at a time where SSE2 is: exactly rounded as std::sqrt (Eigen's fast-math sqrt is not).
void sqrt_in_place(float* x, Index n) {
  Index i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= n; i += 4) _mm_storeu_ps(x + i, _mm_sqrt_ps(_mm_loadu_ps(x + i)));
#endif
  for (; i < n; ++i) x[i] = std::sqrt(x[i]);
}

// What the weights say in one pass: how many exceed FLT_MIN, whether one is positive, whether all are finite.
struct WeightSummary {
  Index kept = 0;
  bool any_positive = false, finite = true;
};
WeightSummary summarize(const float* w, Index begin, Index end) {
  WeightSummary s;
  Index i = begin;
#if defined(__SSE2__)
  // 4 at a time, as lane masks (the scalar loop's compares and bool updates do not vectorise): the same counts.
  const __m128 tiny = _mm_set1_ps(std::numeric_limits<float>::min()), zero = _mm_setzero_ps();
  const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128 magnitude = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  __m128i kept = _mm_setzero_si128();
  __m128 positive = zero, finite = _mm_castsi128_ps(_mm_set1_epi32(-1));
  for (; i + 4 <= end; i += 4) {
    const __m128 x = _mm_loadu_ps(w + i);
    kept = _mm_sub_epi32(kept, _mm_castps_si128(_mm_cmpgt_ps(x, tiny)));  // a true lane is -1
    positive = _mm_or_ps(positive, _mm_cmpgt_ps(x, zero));
    finite = _mm_and_ps(finite, _mm_cmplt_ps(_mm_and_ps(x, magnitude), inf));  // NaN compares false
  }
  alignas(16) std::int32_t counts[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(counts), kept);
  for (const std::int32_t c : counts) s.kept += c;
  s.any_positive = _mm_movemask_ps(positive) != 0;
  s.finite = _mm_movemask_ps(finite) == 0xf;
#endif
  for (; i < end; ++i) {
    s.kept += w[i] > std::numeric_limits<float>::min();
    s.any_positive |= w[i] > 0;
    s.finite &= std::isfinite(w[i]);
  }
  return s;
}

// In chunks, on the loop's threads: counts and flags, the same whatever the threads.
WeightSummary summarize(const Eigen::ArrayXf& w, std::vector<WeightSummary>& parts) {
  constexpr Index kChunk = 8 * kElementChunk;
  parts.resize(static_cast<size_t>(chunk_count(w.size(), kChunk)));
  parallel_ranges(w.size(), kChunk, [&](Index begin, Index end) {
    parts[static_cast<size_t>(begin / kChunk)] = summarize(w.data(), begin, end);
  });
  WeightSummary s;
  for (const WeightSummary& p : parts) {
    s.kept += p.kept;
    s.any_positive |= p.any_positive;
    s.finite &= p.finite;
  }
  return s;
}

bool fail(Result& r, std::string why) {
  r.status = Status::Failed;
  r.message = std::move(why);
  return false;
}

// Failed beats Converged beats MaxIterations.
int rank(CheckStatus s) { return s == CheckStatus::Failed ? 3 : s == CheckStatus::Converged ? 2 : 1; }
}  // namespace

Registration::Registration(const Pipeline& pipeline, Needs needs, const Reference& ref, const PreparedStart& start,
                           TrackedKnn knn, const Eigen::Isometry3d& T0, Result& r)
    : pipeline_(pipeline), needs_(needs), ref_(ref), local_(start.local),
      normals_(ref.cloud.has_normals() ? &ref.cloud.normals : nullptr),
      max_dist2_(pipeline.matcher.kind == MatcherKind::KDTreeVarDist ? &start.max_dist2 : nullptr),
      knn_(std::move(knn)), r_(r) {
  const size_t pairs = static_cast<size_t>(local_.cols()) * static_cast<size_t>(pipeline.matcher.knn);
  reading_ids_.reserve(pairs);
  reference_ids_.reserve(pairs);
  outlier_states_.assign(pipeline.outlier_filters.size(), OutlierState{});
  for (OutlierState& st : outlier_states_) st.point_to_point = &p2p_;  // the array, refilled per iteration
  checker_states_.assign(pipeline.checkers.size(), CheckerState{});
  for (CheckerState& st : checker_states_) st.initial = T0;
}

void Registration::view_matches(const PointCloud& reading, const std::vector<Index>& order, const MatchNeeds& needs) {
  const Index n = static_cast<Index>(order.size());
  if (needs.reading_normals) {
    local_normals_.resize(3, n);
    for (Index j = 0; j < n; ++j) local_normals_.col(j) = reading.normals.col(order[static_cast<size_t>(j)]);
  }
  for (const MatchNeeds::Descriptor& d : needs.reading_descriptors) {
    const Eigen::MatrixXf& all = reading.descriptor(d.name);
    Eigen::MatrixXf& mine = reading_descriptors_[d.name];
    mine.resize(all.rows(), n);
    for (Index j = 0; j < n; ++j) mine.col(j) = all.col(order[static_cast<size_t>(j)]);
  }
  view_.reading_ids = &reading_ids_;
  view_.reference_ids = &reference_ids_;
  view_.reading_normals = needs.reading_normals ? &moved_normals_ : nullptr;
  view_.reference_normals = normals_;
  view_.reading_descriptors = &reading_descriptors_;
  view_.reference_descriptors = &ref_.cloud.descriptors;
  for (OutlierState& st : outlier_states_) st.matches = &view_;
}

// Stage 2 (Table II, data association): the reading moved by T, its kNN (the start's on the first iteration).
bool Registration::match(const Eigen::Isometry3d& T, int iteration, double scale) {
  const auto t0 = Clock::now();
  move_points(T, local_, moved_, scale);
  if (local_normals_.cols() > 0) moved_normals_.noalias() = T.linear().cast<float>() * local_normals_;
  if (iteration > 0) {
    knn_.update(moved_);
    r_.knn_searches += knn_.searched();
  }
  collect_pairs();
  r_.times.matching += since(t0);
  if (!reading_ids_.empty()) return true;
  return fail(r_, max_dist2_ ? "no reading point has a reference neighbour within its own distance (maxDistField)"
                             : "no reading point has a reference neighbour within maxDist");
}

// The pairs m of Eq. 3: every moved reading point with each of its k neighbours found within maxDist (and, for
// KDTreeVarDistMatcher, within the point's own distance: the k nearest within it, as a search bounded by it).
void Registration::collect_pairs() {
  if (!max_dist2_) return collect_pairs_where([](Index, int) { return true; });
  const Eigen::ArrayXf& r2 = *max_dist2_;
  collect_pairs_where([&](Index i, int j) { return knn_.dists2(i)[j] <= r2[i]; });
}

template <class Keep>
void Registration::collect_pairs_where(Keep keep) {
  const size_t most = static_cast<size_t>(moved_.cols()) * static_cast<size_t>(knn_.k());
  reading_ids_.resize(most);
  reference_ids_.resize(most);
  size_t m = 0;
  for (Index i = 0; i < moved_.cols(); ++i) {
    const int* ids = knn_.ids(i);
    for (int j = 0; j < knn_.k(); ++j) {  // written always, kept if valid: no branch to mispredict
      reading_ids_[m] = static_cast<int>(i);
      reference_ids_[m] = ids[j];
      m += ids[j] >= 0 && keep(i, j);
    }
  }
  reading_ids_.resize(m);
  reference_ids_.resize(m);
}

// Stage 3: the weights w(e_m) of Eq. 3, each filter's w of Table I on e = |Tp - q| / s (Eq. 2) with the scale s
// it estimates (Sec. III-C).
bool Registration::weigh(int iteration) {
  const auto t0 = Clock::now();
  compute_errors();
  if (needs_.match_statistics) share_match_statistics();
  weights_.setOnes(p2p_.size());
  for (size_t f = 0; f < pipeline_.outlier_filters.size(); ++f) {
    const OutlierFilter& filter = *pipeline_.outlier_filters[f];
    const bool plane = filter.distance_type() == DistanceType::PointToPlane;
    outlier_states_[f].iteration = iteration;
    filter.apply(plane ? p2plane_ : p2p_, outlier_states_[f], weights_);
  }
  // Robust filters floor rejected weights at FLT_MIN, as libpointmatcher does, so that a filter rejecting
  // everything degrades to L2 (paper, Results); the ratio counts those as rejected.
  thread_local std::vector<WeightSummary> parts;  // kept between iterations: no allocation in the loop
  const WeightSummary w = summarize(weights_, parts);
  r_.inlier_ratio = static_cast<double>(w.kept) / static_cast<double>(weights_.size());
  r_.times.outliers += since(t0);
  if (!w.finite) return fail(r_, "an outlier filter gave a non-finite weight");
  return w.any_positive || fail(r_, "every match was rejected by the outlier filters");
}

// The unscaled errors |Tp - q| of Eq. 2: point-to-point always, point-to-plane when a filter asks for it.
void Registration::compute_errors() {
  const bool point_to_plane = needs_.point_to_plane && normals_;
  const Index m = static_cast<Index>(reading_ids_.size());
  p2p_.resize(m);
  if (point_to_plane) p2plane_.resize(m);
  parallel_ranges(m, kElementChunk, [&](Index begin, Index end) {  // each pair alone: any thread order
    for (Index j = begin; j < end; ++j) {
      const Eigen::Vector3f d = moved_.col(reading_ids_[j]) - ref_.cloud.points.col(reference_ids_[j]);
      p2p_[j] = d.squaredNorm();
      if (point_to_plane) p2plane_[j] = std::abs(ref_.cloud.normals.col(reference_ids_[j]).dot(d));
    }
    sqrt_in_place(p2p_.data() + begin, end - begin);  // in SIMD: one root at a time was 40 % of this loop
  });
}

// ErrorChange's input: Open3D's fitness (matches / (reading points x knn)) and inlier RMSE of this iteration.
void Registration::share_match_statistics() {
  const size_t most = static_cast<size_t>(r_.reading_points) * static_cast<size_t>(knn_.k());
  const double fitness = static_cast<double>(p2p_.size()) / static_cast<double>(most);
  const double rmse = std::sqrt(p2p_.cast<double>().square().mean());
  for (CheckerState& st : checker_states_) {
    st.fitness = fitness;
    st.rmse = rmse;
  }
}

// Stage 4: the weighted least squares of Eq. 3, solved for the step that moves the estimate.
bool Registration::minimize(MinimizerResult& step) {
  const auto t0 = Clock::now();
  const MatchedPairs pairs{moved_, ref_.cloud.points, normals_, reading_ids_, reference_ids_, weights_};
  try {
    step = pipeline_.minimizer->solve(pairs);
  } catch (const Error& e) {  // e.g. non-finite points or normals
    return fail(r_, pipeline_.minimizer->name() + ": " + e.what());
  }
  r_.times.minimization += since(t0);
  if (step.degenerate) {
    r_.degenerate = true;
    r_.message = step.degeneracy;
  }
  return true;
}

std::optional<Matrix6d> Registration::covariance(const MinimizerResult& step) {
  const auto t0 = Clock::now();
  const MatchedPairs pairs{moved_, ref_.cloud.points, normals_, reading_ids_, reference_ids_, weights_};
  std::optional<Matrix6d> c = pipeline_.minimizer->covariance(pairs, step);
  r_.times.minimization += since(t0);
  return c;
}

// Transformation checking (Table II): every checker on the step previous -> T. A non-finite T fails the
// registration whatever they say, and is undone.
Verdict Registration::check(const Eigen::Isometry3d& previous, Eigen::Isometry3d& T) {
  const auto t0 = Clock::now();
  Verdict v;
  for (size_t c = 0; c < pipeline_.checkers.size(); ++c) {
    CheckerState& st = checker_states_[c];
    ++st.iteration;
    const CheckStatus s = pipeline_.checkers[c]->check(previous, T, st);
    if (s == CheckStatus::Continue) continue;
    v.capped |= s != CheckStatus::Converged;
    if (v.status == CheckStatus::Continue || rank(s) > rank(v.status)) {
      v.status = s;
      v.why = pipeline_.checkers[c]->name() + (st.message.empty() ? "" : ": " + st.message);
    }
  }
  r_.times.checking += since(t0);
  if (!T.matrix().allFinite()) {
    v = {CheckStatus::Failed, true, "the estimate became non-finite"};
    T = previous;
  }
  return v;
}

// Coarse-to-fine filters switch once, at the first convergence, and estimate their scale s afresh from the
// residuals (Sec. III-C); each checker restarts its convergence test, the iteration counts go on. Returns
// whether any filter switched.
bool Registration::refine() {
  bool any = false;
  for (size_t f = 0; f < pipeline_.outlier_filters.size(); ++f) {
    OutlierState& st = outlier_states_[f];
    if (!pipeline_.outlier_filters[f]->refines() || st.refined) continue;
    st.refined = true;
    st.scale = std::numeric_limits<double>::quiet_NaN();
    any = true;
  }
  if (any)
    for (size_t c = 0; c < pipeline_.checkers.size(); ++c) pipeline_.checkers[c]->restart(checker_states_[c]);
  return any;
}

}  // namespace robicp
