#include "robicp/tune/consensus.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/util/random.hpp"

namespace robicp::tune {

namespace {
constexpr double kPi = 3.14159265358979323846;

// A registration's final; failed ones (status Failed or a non-finite transform) never agree with anything.
struct Final {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  int filter = 0;  // index in the options' filters
  bool ok = false;
};

std::vector<study::FilterConfig> filters_of(const ConsensusOptions& o) {
  if (!o.filters.empty()) return o.filters;
  std::vector<study::FilterConfig> all;
  for (const std::string& name : paper_filter_names()) all.push_back({name, paper_parameter(name)});
  return all;
}

// One Icp per filter: the base pipeline with its outlier stage replaced (NaN: Table III's "All").
std::vector<Icp> make_icps(const ConsensusOptions& o) {
  const Pipeline base = o.config.empty() ? default_pipeline() : load_pipeline(o.config);
  std::vector<Icp> icps;
  for (const study::FilterConfig& f : filters_of(o)) icps.emplace_back(paper_pipeline(base, f.filter, f.parameter));
  return icps;
}

bool agree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const ConsensusOptions& o) {
  return translation_error(a, b) <= o.tolerance_m && rotation_error(a, b) * 180 / kPi <= o.tolerance_deg;
}

int thread_count(const ConsensusOptions& o) {
  return o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// fn(i) for i in [0, n) on `threads` threads; each i writes only its own outputs, so the results do not
// depend on the thread count. The first exception is rethrown.
template <class Fn>
void for_each_index(int n, int threads, const Fn& fn) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex mutex;
  auto worker = [&] {
    for (int i; (i = next++) < n;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

Final register_once(const Icp& icp, const PointCloud& reading, const Reference& ref, const Eigen::Isometry3d& start,
                    const PreparedStart* prepared, int filter) {
  const Result r = icp.align(reading, ref, start, prepared);
  return {r.transform, filter, r.ok() && r.transform.matrix().allFinite()};
}

// Every filter from every start: run f * starts + s holds filter f from start s.
std::vector<Final> register_all(const std::vector<Icp>& icps, const PointCloud& reading, const Reference& ref,
                                const std::vector<Eigen::Isometry3d>& starts, int threads) {
  const int n_starts = static_cast<int>(starts.size()), n = static_cast<int>(icps.size()) * n_starts;
  std::vector<std::shared_ptr<const PreparedStart>> prepared(starts.size());
  for_each_index(n_starts, threads, [&](int s) { prepared[s] = icps[0].prepare_start(reading, ref, starts[s]); });
  std::vector<Final> finals(static_cast<size_t>(n));
  for_each_index(n, threads, [&](int i) {
    const int f = i / n_starts, s = i % n_starts;
    finals[i] = register_once(icps[f], reading, ref, starts[s], prepared[s].get(), f);
  });
  return finals;
}

// The finals within tolerance of finals[i] (itself included), and how many filters they come from.
struct Cluster {
  int center = -1;
  std::vector<int> members;
  std::set<int> filters;
};

Cluster cluster_around(const std::vector<Final>& finals, size_t i, const ConsensusOptions& o) {
  Cluster c;
  c.center = static_cast<int>(i);
  if (!finals[i].ok) return c;
  for (size_t j = 0; j < finals.size(); ++j)
    if (finals[j].ok && agree(finals[i].transform, finals[j].transform, o)) {
      c.members.push_back(static_cast<int>(j));
      c.filters.insert(finals[j].filter);
    }
  return c;
}

// The mode of the finals: the cluster of the most filters, then of the most finals, then the first.
Cluster mode_of(const std::vector<Final>& finals, const ConsensusOptions& o) {
  Cluster best;
  for (size_t i = 0; i < finals.size(); ++i) {
    Cluster c = cluster_around(finals, i, o);
    if (c.filters.size() > best.filters.size() ||
        (c.filters.size() == best.filters.size() && c.members.size() > best.members.size()))
      best = std::move(c);
  }
  return best;
}

// Chordal L2 mean: the rotation nearest (Frobenius) to the mean of the rotation matrices, the mean translation.
Eigen::Isometry3d chordal_mean(const std::vector<Eigen::Isometry3d>& transforms) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& x : transforms) r += x.linear(), t += x.translation();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  mean.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  mean.translation() = t / static_cast<double>(transforms.size());
  return mean;
}

// The robust average of the refined finals: the chordal mean of their own mode at a quarter of the tolerance,
// so that the finals a filter's bias moves away (L2's under outliers) do not pull the mean.
Eigen::Isometry3d robust_mean(const std::vector<Final>& refined, const Eigen::Isometry3d& from, ConsensusOptions o) {
  o.tolerance_m /= 4, o.tolerance_deg /= 4;
  const Cluster mode = mode_of(refined, o);
  if (mode.members.empty()) return from;
  std::vector<Eigen::Isometry3d> kept;
  for (int m : mode.members) kept.push_back(refined[static_cast<size_t>(m)].transform);
  return chordal_mean(kept);
}

Error no_consensus(const std::vector<Final>& finals, const ConsensusOptions& o, const std::string& why) {
  int failed = 0;
  for (const Final& f : finals) failed += !f.ok;
  char tolerance[64];
  std::snprintf(tolerance, sizeof tolerance, "%g m and %g deg", o.tolerance_m, o.tolerance_deg);
  return Error("no consensus of " + std::to_string(finals.size()) + " registrations (" + std::to_string(failed) +
               " failed): " + why + " within " + tolerance +
               "; the clouds may not overlap, or the initial transform is too far off");
}
}  // namespace

Consensus consensus_transform(const PointCloud& reference, const PointCloud& reading,
                              const Eigen::Isometry3d& initial, const ConsensusOptions& options) {
  if (options.starts < 1) throw Error("consensus: starts must be at least 1, not " + std::to_string(options.starts));
  const std::vector<Icp> icps = make_icps(options);
  const int threads = thread_count(options);
  Icp prepare = icps[0];  // the filters of both clouds do not depend on the outlier stage
  prepare.set_threads(threads);
  const auto ref = prepare.prepare_reference(reference, derive_seed(options.seed, 1));
  const PointCloud filtered = prepare.filter_reading(reading, derive_seed(options.seed, 2));

  std::vector<Eigen::Isometry3d> starts;
  for (int s = 0; s < options.starts; ++s)
    starts.push_back(initial * random_perturbation(derive_seed(derive_seed(options.seed, 3), s),
                                                   options.max_translation, options.max_angle_deg));
  const std::vector<Final> finals = register_all(icps, filtered, *ref, starts, threads);
  const Cluster mode = mode_of(finals, options);
  if (mode.members.size() < 2) throw no_consensus(finals, options, "no two of them agree");

  // Refined: each filter of the mode registers again from the mode's final; the result is a robust mean of
  // those refined finals (a mean of several filters' finals averages their noise).
  const Eigen::Isometry3d from = finals[static_cast<size_t>(mode.center)].transform;
  std::vector<Icp> refiners;
  for (int f : mode.filters) refiners.push_back(icps[static_cast<size_t>(f)]);
  Consensus out;
  out.transform = robust_mean(register_all(refiners, filtered, *ref, {from}, threads), from, options);
  out.total = static_cast<int>(finals.size());
  for (const Final& f : finals) out.agreeing += f.ok && agree(f.transform, out.transform, options);
  if (out.agreeing < 2) throw no_consensus(finals, options, "their mode, refined, is within tolerance of fewer than two");
  return out;
}

}  // namespace robicp::tune
