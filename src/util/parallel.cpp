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
thread_local int t_budget = 1;
thread_local bool t_worker = false;  // a thread of the pool: its loops stay serial

// Threads that wait for work spin this many pauses (tens of microseconds: an ICP iteration's next loop comes
// sooner) and then sleep, so a busy machine's other processes get the cores back.
constexpr int kSpins = 20000;

// The job of one parallel loop: chunks taken in turn by whoever is free, the caller included.
struct Job {
  ChunkTask task{};
  Index chunks = 0;
  int helpers = 0;  // pool threads that may join
  std::atomic<Index> next{0}, done{0};
  std::atomic<int> joined{0};
  std::mutex error_mutex;
  std::exception_ptr error;

  void work() {
    for (Index c; (c = next.fetch_add(1)) < chunks; done.fetch_add(1)) {
      try {
        task.run(task.context, c);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  }
};

// Persistent threads (one fewer than the cores); one loop at a time: a second one runs on its caller alone.
class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool(hardware_threads() - 1);  // never destroyed: its threads outlive main
    return *pool;
  }
  int size() const { return size_; }

  // False if another loop is running (the caller then runs its chunks itself).
  bool run(Job& job) {
    const std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    {
      const std::lock_guard<std::mutex> lock(m_);
      job_ = &job;
      generation_.store(generation_.load() + 1);
    }
    wake_.notify_all();
    job.work();
    // Until no helper holds the job (it lives on the caller's stack): a short spin, then a sleep.
    for (int spin = 0; spin < kSpins && active_.load() > 0; ++spin) ROBICP_PAUSE();
    std::unique_lock<std::mutex> lock(m_);
    job_ = nullptr;
    idle_.wait(lock, [this] { return active_.load() == 0; });
    return true;
  }

 private:
  explicit Pool(int n) : size_(std::max(0, n)) {
    for (int i = 0; i < size_; ++i) std::thread([this] { serve(); }).detach();
  }

  void serve() {
    t_worker = true;
    std::uint64_t seen = 0;
    for (;;) {
      for (int spin = 0; spin < kSpins && generation_.load() == seen; ++spin) ROBICP_PAUSE();
      Job* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return generation_.load() != seen; });
        seen = generation_.load();
        if (job_ == nullptr || job_->joined.load() >= job_->helpers) continue;  // too late, or not wanted
        job = job_;
        job->joined.fetch_add(1);
        active_.fetch_add(1);
      }
      job->work();
      {
        const std::lock_guard<std::mutex> lock(m_);
        active_.fetch_sub(1);
      }
      idle_.notify_all();
    }
  }

  const int size_;
  std::mutex busy_;  // held by the loop that runs
  std::mutex m_;     // guards job_ and the changes of generation_ and active_ (read without it while spinning)
  std::condition_variable wake_, idle_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> active_{0};  // helpers inside job_->work()
  Job* job_ = nullptr;
};
}  // namespace

int hardware_threads() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int thread_budget() { return t_budget; }

ThreadBudget::ThreadBudget(int threads) : previous_(t_budget) {
  if (t_worker) return;  // on a parallel loop's thread: stays serial
  t_budget = threads <= 0 ? hardware_threads() : threads;
}

ThreadBudget::~ThreadBudget() { t_budget = previous_; }

void run_chunks(Index chunks, ChunkTask task) {
  const int threads = static_cast<int>(std::min<Index>(t_budget, chunks));
  Job job;
  job.task = task;
  job.chunks = chunks;
  job.helpers = threads - 1;
  if (threads <= 1 || Pool::instance().size() == 0 || !Pool::instance().run(job)) job.work();
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace robicp
