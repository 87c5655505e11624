#pragma once
// Work split into fixed chunks, run on the threads the calling thread may use (Icp::set_threads) from one pool
// of persistent threads. The chunks do not depend on the thread count and each writes only its own outputs, so
// the results are the same bits whatever the number of threads.
#include <algorithm>

#include "robicp/cloud.hpp"

namespace robicp {

// Threads the parallel loops started by this thread may use; 1 unless a ThreadBudget says otherwise. A chunk
// runs with its loop's budget, whichever thread runs it: a loop inside a chunk (the filter chains of the two
// clouds, run at once) takes the threads the other chunks leave idle.
int thread_budget();

// Sets this thread's budget for its lifetime (0: every core), then restores the previous one.
class ThreadBudget {
 public:
  explicit ThreadBudget(int threads);
  ~ThreadBudget();
  ThreadBudget(const ThreadBudget&) = delete;
  ThreadBudget& operator=(const ThreadBudget&) = delete;

 private:
  int previous_;
};

// Every core of the machine (the affinity mask's).
int hardware_threads();

// A chunk's work without its type: run(context, chunk). No std::function: the ICP loop calls this every
// iteration and must not allocate.
struct ChunkTask {
  void (*run)(const void* context, Index chunk);
  const void* context;
};
void run_chunks(Index chunks, ChunkTask task);

// fn(c) for every chunk c in [0, chunks), each once, on up to thread_budget() threads. An exception thrown by
// fn is rethrown here (the first one).
template <class Fn>
void parallel_chunks(Index chunks, const Fn& fn) {
  run_chunks(chunks, {[](const void* f, Index c) { (*static_cast<const Fn*>(f))(c); }, &fn});
}

// Chunk size of loops whose items are each computed alone (their results do not depend on the chunks): small
// enough that the threads finish within a few microseconds of each other.
constexpr Index kElementChunk = 2048;

// The chunk count of n items in chunks of `size`.
inline Index chunk_count(Index n, Index size) { return (n + size - 1) / size; }

// fn(begin, end) for the chunks [0, size), [size, 2 size), ... of [0, n), as parallel_chunks.
template <class Fn>
void parallel_ranges(Index n, Index size, Fn fn) {
  parallel_chunks(chunk_count(n, size), [&](Index c) { fn(c * size, std::min(n, (c + 1) * size)); });
}

}  // namespace robicp
