#include "util/parallel.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define ROBICP_PAUSE() _mm_pause()
#else
#define ROBICP_PAUSE() std::this_thread::yield()
#endif

namespace robicp {

namespace {
struct Job;
thread_local int t_budget = 1;
thread_local Job* t_job = nullptr;  // the job whose chunk this thread runs, if any

// Threads that wait for work spin this many pauses (tens of microseconds: an ICP iteration's next loop comes
// sooner) and then sleep, so a busy machine's other processes get the cores back.
constexpr int kSpins = 20000;

// The job of one parallel loop: chunks taken in turn by whoever is free, the caller included. Its chunks run
// with the caller's budget, so a loop inside a chunk may use the threads the others have left.
struct Job {
  ChunkTask task{};
  Index chunks = 0;
  int budget = 1;
  int helpers = 0;       // pool threads that may join
  Job* parent = nullptr;  // the job in whose chunk the caller started this one
  Job* next_open = nullptr;
  std::atomic<Index> next{0};
  std::atomic<int> joined{0}, active{0};  // active: helpers inside work()
  std::mutex error_mutex;
  std::exception_ptr error;

  bool joinable() const { return joined.load() < helpers && next.load() < chunks; }
  bool within(const Job* ancestor) const {
    for (const Job* j = parent; j != nullptr; j = j->parent)
      if (j == ancestor) return true;
    return false;
  }
  void work() {
    Job* const outer_job = t_job;
    const int outer_budget = t_budget;
    t_job = this;
    t_budget = budget;
    for (Index c; (c = next.fetch_add(1)) < chunks;) {
      try {
        task.run(task.context, c);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
    t_job = outer_job;
    t_budget = outer_budget;
  }
};

// Persistent threads (one fewer than the cores) serving every open job, the newest first. A caller whose
// chunks are done helps, until its helpers are done, the loops their chunks started (never another caller's:
// a chunk may hold per-thread buffers that an unrelated chunk would reuse).
class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool(hardware_threads() - 1);  // never destroyed: its threads outlive main
    return *pool;
  }
  int size() const { return size_; }

  void run(Job& job) {
    {
      const std::lock_guard<std::mutex> lock(m_);
      job.parent = t_job;
      job.next_open = open_;
      open_ = &job;
      generation_.store(generation_.load() + 1);
    }
    changed_.notify_all();
    job.work();
    {
      const std::lock_guard<std::mutex> lock(m_);
      Job** at = &open_;
      while (*at != &job) at = &(*at)->next_open;
      *at = job.next_open;  // no helper joins from now on
    }
    wait_for_helpers(job);
  }

 private:
  explicit Pool(int n) : size_(std::max(0, n)) {
    for (int i = 0; i < size_; ++i) std::thread([this] { serve(); }).detach();
  }

  // The newest open job that takes a helper (and started within `ancestor`'s chunks, if given), joined; or null.
  // Under m_.
  Job* join(const Job* ancestor) {
    for (Job* j = open_; j != nullptr; j = j->next_open) {
      if (!j->joinable() || (ancestor != nullptr && !j->within(ancestor))) continue;
      j->joined.fetch_add(1);
      j->active.fetch_add(1);
      return j;
    }
    return nullptr;
  }

  void help(Job& job) {
    job.work();
    {
      const std::lock_guard<std::mutex> lock(m_);
      job.active.fetch_sub(1);  // the job's last use: its caller may return
    }
    changed_.notify_all();
  }

  // Until no helper holds the job (it lives on the caller's stack), helping the loops their chunks started.
  void wait_for_helpers(Job& job) {
    std::uint64_t seen = 0;
    for (;;) {
      for (int spin = 0; spin < kSpins && job.active.load() > 0 && generation_.load() == seen; ++spin) ROBICP_PAUSE();
      Job* inner = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        if (job.active.load() == 0) return;
        inner = join(&job);
        if (inner == nullptr) {
          if (generation_.load() == seen) changed_.wait(lock);
          seen = generation_.load();
          continue;
        }
      }
      help(*inner);
    }
  }

  void serve() {
    std::uint64_t seen = 0;
    for (;;) {
      for (int spin = 0; spin < kSpins && generation_.load() == seen; ++spin) ROBICP_PAUSE();
      Job* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        job = join(nullptr);
        if (job == nullptr) {
          changed_.wait(lock, [&] { return generation_.load() != seen; });
          seen = generation_.load();
          continue;
        }
      }
      help(*job);
    }
  }

  const int size_;
  std::mutex m_;  // guards open_ and the changes of generation_ and of the jobs' joined and active
  std::condition_variable changed_;  // a job opened, or a helper left one
  std::atomic<std::uint64_t> generation_{0};  // of open_ (read without m_ while spinning)
  Job* open_ = nullptr;  // the jobs that may still take helpers, newest first
};
}  // namespace

int hardware_threads() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int thread_budget() { return t_budget; }

ThreadBudget::ThreadBudget(int threads) : previous_(t_budget) {
  t_budget = threads <= 0 ? hardware_threads() : threads;
}

ThreadBudget::~ThreadBudget() { t_budget = previous_; }

void run_chunks(Index chunks, ChunkTask task) {
  Job job;
  job.task = task;
  job.chunks = chunks;
  job.budget = t_budget;
  job.helpers = static_cast<int>(std::min<Index>(t_budget, chunks)) - 1;
  if (job.helpers <= 0 || Pool::instance().size() == 0) job.work();
  else Pool::instance().run(job);
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace robicp
