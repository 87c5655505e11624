#include "robicp/study/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/study/cluster/plan_file.hpp"
#include "robicp/study/results_db.hpp"
#include "robicp/study/runners.hpp"
#include "robicp/support/progress.hpp"
#include "robicp/util/memory.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study {

namespace {
std::atomic<bool> g_stop{false};  // set by SIGINT/SIGTERM: finish the registrations in flight, commit, return
extern "C" void on_signal(int) { g_stop = true; }

// SIGINT/SIGTERM stop the run gracefully while it lives; the previous handlers come back however it ends.
struct StopOnSignals {
  using Handler = void (*)(int);
  Handler old_int = std::signal(SIGINT, on_signal), old_term = std::signal(SIGTERM, on_signal);
  ~StopOnSignals() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
};

// One Icp per configuration: the plan's pipeline with its outlier stage replaced.
std::vector<std::unique_ptr<Icp>> make_icps(const Plan& plan) {
  const Pipeline base = plan.options().config.empty() ? default_pipeline() : load_pipeline(plan.options().config);
  std::vector<std::unique_ptr<Icp>> icps;
  for (const FilterConfig& c : plan.configs()) {
    const double p = std::isnan(c.parameter) ? 1.0 : c.parameter;  // NaN: a filter without parameter (L1, L2)
    icps.push_back(std::make_unique<Icp>(paper_pipeline(base, c.filter, p)));
  }
  return icps;
}

// Each perturbation of a pair prepared once (Icp::prepare_start), by the first job that needs it, for every
// filter configuration (the first iteration's matches do not depend on it).
class StartCache {
 public:
  StartCache(const Plan& plan, const StudyPair& pair, int pair_index, const Reference& ref, const PointCloud& reading)
      : plan_(plan), pair_(pair), pair_index_(pair_index), ref_(ref), reading_(reading),
        once_(static_cast<size_t>(plan.options().perturbations)), starts_(once_.size()) {}

  const PreparedStart& get(const Icp& icp, int perturbation) {
    const size_t p = static_cast<size_t>(perturbation);
    std::call_once(once_[p], [&] {
      starts_[p] = icp.prepare_start(reading_, ref_, plan_.initial(pair_, pair_index_, perturbation));
    });
    return *starts_[p];
  }

 private:
  const Plan& plan_;
  const StudyPair& pair_;
  int pair_index_;
  const Reference& ref_;
  const PointCloud& reading_;
  std::vector<std::once_flag> once_;
  std::vector<std::shared_ptr<const PreparedStart>> starts_;
};

// The registration of one job, as a row.
Row run_job(const Plan& plan, const Icp& icp, const StudyPair& pair, const Reference& ref,
            const PointCloud& reading, StartCache& starts, std::int64_t id) {
  const JobKey k = plan.job(id);
  Row r;
  r.job_id = id;
  r.dataset = pair.dataset;
  r.environment = pair.environment;
  r.pair = k.pair;
  r.reference = pair.reference;
  r.reading = pair.reading;
  r.overlap = pair.overlap;
  r.filter = plan.configs()[k.config].filter;
  r.parameter = plan.configs()[k.config].parameter;
  r.perturbation = plan.options().first_perturbation + k.perturbation;
  r.initial = plan.initial(pair, k.pair, k.perturbation);
  const Result res = icp.align(reading, ref, r.initial, &starts.get(icp, k.perturbation));
  r.final_ = res.transform;
  r.dt = translation_error(pair.truth, res.transform);
  r.dtheta = rotation_error(pair.truth, res.transform);
  r.iterations = res.iterations;
  r.status = to_string(res.status);
  r.seconds = res.times.total;
  return r;
}

// Inside a Slurm task, the CPUs it was given; else every core.
int default_threads() {
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) {
    const int n = std::atoi(slurm);
    if (n > 0) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// A new database records the plan and the shard; a used one must hold this plan's shard.
void adopt_plan(ResultsDb& db, const Plan& plan, const RunOptions& opt) {
  const std::string text = plan.to_text(), stored = db.meta("plan");
  const std::string shard = opt.shard >= 0 ? std::to_string(opt.shard) + "/" + std::to_string(opt.shards) : "all";
  if (stored.empty()) {
    db.set_meta("plan", text);
    db.set_meta("plan_yaml", plan_yaml(PlanFile{plan.options(), opt.shards}));
    db.set_meta("shard", shard);
    return;
  }
  if (stored != text)
    throw Error(opt.database + ": holds results of another plan; run with the same options or another --db.\nstored plan:\n" + stored);
  const std::string stored_shard = db.meta("shard").empty() ? "all" : db.meta("shard");
  if (stored_shard != shard)
    throw Error(opt.database + ": holds shard " + stored_shard + " of this plan, not " + shard + "; give each shard its own --db");
}

// The pairs a run covers.
struct Selection {
  std::vector<int> pairs;
};

// Rows of the selection stored now, by whoever ran them.
std::int64_t stored_now(const Plan& plan, const Selection& sel, const ResultsDb& db) {
  std::int64_t n = 0;
  const std::vector<std::int64_t> done = db.done_ids();
  for (int p : sel.pairs) {
    const std::int64_t first = plan.job_id({p, 0, 0}), end = first + plan.jobs_per_pair();
    n += std::lower_bound(done.begin(), done.end(), end) - std::lower_bound(done.begin(), done.end(), first);
  }
  return n;
}

// The shard's pairs, the ones asked for, or all; counts their jobs and those stored in `sum`.
Selection select_jobs(const Plan& plan, const RunOptions& opt, const ResultsDb& db, RunSummary& sum) {
  Selection sel;
  sel.pairs = opt.shard >= 0 ? shard_pairs(plan.pair_count(), opt.shards, opt.shard) : opt.pairs;
  if (sel.pairs.empty())
    for (int p = 0; p < plan.pair_count(); ++p) sel.pairs.push_back(p);
  for (int p : sel.pairs)
    if (p < 0 || p >= plan.pair_count()) throw Error("pair " + std::to_string(p) + " is not in the plan");
  sum.total = static_cast<std::int64_t>(sel.pairs.size()) * plan.jobs_per_pair();
  sum.already = stored_now(plan, sel, db);
  return sel;
}

// The ids of one pair that its workers run: claimed in batches by the committing thread, ahead of the workers.
struct JobQueue {
  std::mutex mutex;
  std::deque<std::int64_t> ids;
  bool exhausted = false;  // nothing more to claim for this pair

  void add(const std::vector<std::int64_t>& more) {
    std::lock_guard<std::mutex> lock(mutex);
    ids.insert(ids.end(), more.begin(), more.end());
    exhausted |= more.empty();
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return ids.size();
  }
  // The next id; -1 when there is none yet, -2 when there will be none.
  std::int64_t pop() {
    std::lock_guard<std::mutex> lock(mutex);
    if (ids.empty()) return exhausted ? -2 : -1;
    const std::int64_t id = ids.front();
    ids.pop_front();
    return id;
  }
};

// Where the workers' rows go: committed by the calling thread, counted in the summary and the progress bar.
// It also claims the next batches, sized to about a second of work, so that processes sharing the database
// end together.
struct Sink {
  Sink(ResultsDb& d, Runner& r, const RunOptions& o, Progress& b, RunSummary& s, int t)
      : db(d), runner(r), opt(o), bar(b), sum(s), threads(t) {}
  ResultsDb& db;
  Runner& runner;
  const RunOptions& opt;
  Progress& bar;
  RunSummary& sum;
  const int threads;
  const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::int64_t claimed = 0;        // ids claimed so far (bounded by max_jobs)
  std::int64_t done_here = 0;      // rows run by this process, stored or not
  std::mutex mutex;
  std::vector<Row> pending;        // rows done, not yet committed
  std::exception_ptr failure;      // a worker's
  std::atomic<int> running{0};     // workers still running

  void push(Row row) {
    std::lock_guard<std::mutex> lock(mutex);
    pending.push_back(std::move(row));
  }
  // Past the run's time limit: no new job starts.
  bool out_of_time() const {
    return opt.time_limit >= 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= opt.time_limit;
  }
  void fail(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex);
    failure = e;
    g_stop = true;
  }
  void flush() {
    std::vector<Row> batch;
    {
      std::lock_guard<std::mutex> lock(mutex);
      batch.swap(pending);
    }
    sum.ran += db.insert(batch);
    done_here += static_cast<std::int64_t>(batch.size());
    if (opt.progress) bar.add(static_cast<std::int64_t>(batch.size()));
  }
  std::int64_t batch_size() const {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::int64_t per_second = s > 0.5 ? static_cast<std::int64_t>(static_cast<double>(done_here) / s) : 0;
    std::int64_t n = std::clamp<std::int64_t>(per_second, 2 * threads, 4096);
    if (opt.max_jobs >= 0) n = std::min(n, opt.max_jobs - claimed);
    return n;
  }
  // Up to a batch of ids of [first, end) (`alone`: only if no other process claimed there).
  std::vector<std::int64_t> claim(std::int64_t first, std::int64_t end, bool alone) {
    const std::int64_t n = out_of_time() ? 0 : batch_size();
    std::vector<std::int64_t> ids = n > 0 ? runner.claim(first, end, n, alone) : std::vector<std::int64_t>{};
    claimed += static_cast<std::int64_t>(ids.size());
    return ids;
  }
};

// One pair's jobs, being run.
struct PairJobs {
  int pair = 0;
  std::int64_t first = 0, end = 0;
  JobQueue queue;
};

// Commits regularly while the workers run, so a kill loses only what is in flight, and claims more of the
// pair when its queue runs low; then commits once more at the end.
void commit_while_running(std::vector<std::thread>& pool, Sink& sink, PairJobs& jobs) {
  auto last = std::chrono::steady_clock::now();
  try {
    while (sink.running > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (!jobs.queue.exhausted && !g_stop && jobs.queue.size() <= static_cast<size_t>(4 * sink.threads))
        jobs.queue.add(sink.claim(jobs.first, jobs.end, false));
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() < sink.opt.flush_seconds) continue;
      sink.flush();
      last = std::chrono::steady_clock::now();
    }
    for (auto& th : pool) th.join();
    sink.flush();
  } catch (const StoreError& e) {  // a failed write (full disk...): stop the workers; committed rows stay
    g_stop = true;
    for (auto& th : pool)
      if (th.joinable()) th.join();
    throw Error(std::string(e.what()) + "\n" + std::to_string(sink.db.count()) + " registrations stored before are kept; " +
                e.remedy + " and run the same command again to go on");
  }
}

// The claimed jobs of `jobs.pair` (and those claimed while they run) on `threads` workers; the pair's
// preprocessing is shared by its jobs and seeded by the pair.
void run_pair(const Plan& plan, const std::vector<std::unique_ptr<Icp>>& icps, const StudyPair& pair, PairJobs& jobs,
              int threads, Sink& sink) {
  const std::uint64_t seed = derive_seed(plan.options().seed, 5000 + jobs.pair);
  const auto ref = icps[0]->prepare_reference(pair.load_reference(), derive_seed(seed, 1));
  const PointCloud reading = icps[0]->filter_reading(pair.load_reading(), derive_seed(seed, 2));
  StartCache starts(plan, pair, jobs.pair, *ref, reading);
  sink.running = threads;
  auto worker = [&] {
    try {
      for (std::int64_t id; !g_stop && !sink.out_of_time() && (id = jobs.queue.pop()) != -2;) {
        if (id == -1) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          continue;
        }
        sink.push(run_job(plan, *icps[static_cast<size_t>(plan.job(id).config)], pair, *ref, reading, starts, id));
      }
    } catch (...) {
      sink.fail(std::current_exception());
    }
    --sink.running;
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  commit_while_running(pool, sink, jobs);
  if (sink.failure) std::rethrow_exception(sink.failure);
}

// The next pair to work on and its first claimed ids: a pair no other process works on if there is one, else
// one whose jobs are not all claimed. False when every job of the selection is stored or claimed.
bool next_pair(const Plan& plan, const Selection& sel, Sink& sink, PairJobs& jobs) {
  for (const bool alone : {true, false})
    for (int p : sel.pairs) {
      if (g_stop || sink.out_of_time()) return false;
      const std::int64_t first = plan.job_id({p, 0, 0}), end = first + plan.jobs_per_pair();
      std::vector<std::int64_t> ids = sink.claim(first, end, alone);
      if (ids.empty()) continue;
      jobs.pair = p, jobs.first = first, jobs.end = end;
      jobs.queue.add(ids);
      return true;
    }
  return false;
}

}  // namespace

RunSummary run_study(const Plan& plan, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  retain_freed_memory();  // workers allocate and free buffers per registration
  ResultsDb db(opt.database);
  Runner runner(db, "study run");
  db.transaction([&] { adopt_plan(db, plan, opt); });  // two runs starting on a new database: one plan
  const std::vector<StudyPair> pairs = plan.resolve_pairs();
  const auto icps = make_icps(plan);
  RunSummary sum;
  const Selection sel = select_jobs(plan, opt, db, sum);

  g_stop = false;
  const StopOnSignals signals;
  const int threads = opt.threads > 0 ? opt.threads : default_threads();
  Progress bar(opt.label, sum.total, sum.already);
  if (opt.time_limit >= 0) bar.set_time_limit(opt.time_limit);
  Sink sink(db, runner, opt, bar, sum, threads);
  for (auto jobs = std::make_unique<PairJobs>(); next_pair(plan, sel, sink, *jobs); jobs = std::make_unique<PairJobs>()) {
    run_pair(plan, icps, pairs[static_cast<size_t>(jobs->pair)], *jobs, threads, sink);
    runner.release(jobs->first, jobs->end);
  }
  if (opt.progress) bar.finish();
  sum.interrupted = g_stop && !sink.failure;
  sum.timed_out = sink.out_of_time();
  sum.others = stored_now(plan, sel, db) - sum.already - sum.ran;
  for (const RunnerInfo& r : live_runners(db))
    if (r.id != runner.info().id) sum.still_running.push_back(r.text());
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace robicp::study
