#include "util/parallel.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif
#include <sched.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

namespace robicp {

namespace {
thread_local int t_budget = 1;
}  // namespace

int hardware_threads() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int thread_budget() { return t_budget; }

ThreadBudget::ThreadBudget(int threads) : previous_(t_budget) {
#if defined(_OPENMP)
  if (omp_in_parallel()) return;  // on a parallel loop's thread: stays serial
#endif
  t_budget = threads <= 0 ? hardware_threads() : threads;
}

ThreadBudget::~ThreadBudget() { t_budget = previous_; }

void parallel_chunks(Index chunks, const std::function<void(Index)>& fn) {
#if defined(_OPENMP)
  const int threads = static_cast<int>(std::min<Index>(t_budget, chunks));
#else
  const int threads = 1;
#endif
  if (threads <= 1) {
    for (Index c = 0; c < chunks; ++c) fn(c);
    return;
  }
  std::exception_ptr first;
  std::mutex m;
#if defined(_OPENMP)
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
#endif
  for (Index c = 0; c < chunks; ++c) {
    try {
      fn(c);  // t_budget is 1 on the pool's threads: what fn starts runs serially
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace robicp
