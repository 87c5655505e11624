#pragma once
// Runs a plan's registrations on local threads into a results database, resuming where it stopped.
#include <cstdint>
#include <string>
#include <vector>

#include "robicp/study/plan.hpp"

namespace robicp::study {

struct RunOptions {
  std::string database;         // SQLite file; created if missing
  int threads = 0;              // 0 = $SLURM_CPUS_PER_TASK inside a Slurm task, else all cores
  bool progress = true;         // progress bar on stderr
  std::int64_t max_jobs = -1;   // stop after this many new registrations (tests); -1 = all
  std::vector<int> pairs;       // restrict to these pair indices; empty = all
  int shard = -1, shards = 1;   // run shard `shard` of `shards` (its pairs; recorded in the database)
  double flush_seconds = 0.5;   // results are committed at least this often
  double time_limit = -1;       // seconds: past it no new job starts, the ones running finish; -1 = none
  std::string label = "study";  // of the progress bar
};

struct RunSummary {
  std::int64_t total = 0;      // jobs of the selected pairs
  std::int64_t already = 0;    // found in the database at start
  std::int64_t ran = 0;        // run and stored by this process
  std::int64_t others = 0;     // stored meanwhile by other processes sharing the database
  std::vector<std::string> still_running;  // other processes on the database at the end
  double seconds = 0;
  bool interrupted = false;    // stopped by SIGINT/SIGTERM
  bool timed_out = false;      // stopped by time_limit
};

// Processes running the same plan on one database share its jobs: each claims batches of jobs (runners.hpp)
// and returns when every job is stored or claimed by another live process. Throws robicp::Error if the
// database holds results of a different plan, cannot be written, or is written by a process it cannot share
// it with (a merge; any other process on a network file system).
RunSummary run_study(const Plan& plan, const RunOptions& options);

}  // namespace robicp::study
