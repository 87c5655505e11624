#pragma once
// The processes writing a results database (table `runners`) and the job ranges each has claimed (table
// `claims`), so that several `study run` on one database share the plan's jobs and a merge or a network file
// system gets one writer. A runner is gone, and its claims free, when its pid no longer exists on the same
// host, or when its heartbeat (refreshed every kHeartbeatSeconds) is older than kStaleSeconds.
#include <cstdint>
#include <string>
#include <thread>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <vector>

#include "robicp/study/results_db.hpp"

namespace robicp::study {

constexpr double kHeartbeatSeconds = 2, kStaleSeconds = 30;

struct RunnerInfo {
  std::int64_t id = 0;
  std::string command;  // "study run", "study merge"
  long pid = 0;
  std::string host;
  double started = 0, heartbeat = 0;  // seconds since the epoch
  bool exclusive = false;             // on a network file system: alone on the database
  std::string text() const;           // "`robicp study run` (pid 123 on host node7, started 2026-12-18 14:07:01 UTC)"
};

// The live runners of a database (none if it has no runners table), read without changing it.
std::vector<RunnerInfo> live_runners(const ResultsDb& db);

// This process as a runner of `db`: registered by the constructor, which first drops gone runners and their
// claims, and throws naming the live runner it cannot share the database with (a merge; anyone on a network
// file system), after waiting up to kStaleSeconds for one on another host whose heartbeat stands still.
// Removed with its claims by the destructor; a thread refreshes its heartbeat meanwhile. One per process.
class Runner {
 public:
  Runner(ResultsDb& db, const std::string& command);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  // Claims, in one transaction, up to `n` ascending ids of [first, end) that are neither stored nor claimed by
  // a live runner (gone runners are dropped first). With `alone`, none if another live runner holds a claim
  // there (another process works on that pair: take a pair of its own first).
  std::vector<std::int64_t> claim(std::int64_t first, std::int64_t end, std::int64_t n, bool alone);
  // Drops this runner's claims in [first, end) (their jobs are stored).
  void release(std::int64_t first, std::int64_t end);
  const RunnerInfo& info() const { return me_; }

 private:
  std::optional<RunnerInfo> try_register();  // registers, or returns the live runner in the way
  void beat_until_stopped();
  ResultsDb& db_;
  RunnerInfo me_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread heart_;
};

}  // namespace robicp::study
