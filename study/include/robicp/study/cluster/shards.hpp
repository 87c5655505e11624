#pragma once
// The shards of a plan file: how far each one is, and their merge into one results database that holds
// every job of the plan exactly once.
#include <cstdint>
#include <string>
#include <vector>

#include "robicp/study/cluster/plan_file.hpp"

namespace robicp::study {

struct ShardStatus {
  int shard = 0;
  std::vector<int> pairs;
  std::string database;        // its default path next to the plan file
  bool exists = false;
  std::int64_t done = 0, total = 0;
  std::string error;           // the database exists but cannot be read, or holds another plan
  bool complete() const { return exists && error.empty() && done == total; }
};

// Status of every shard of the plan file, from the databases at their default paths.
std::vector<ShardStatus> shard_status(const std::string& plan_path);

struct MergeOptions {
  bool allow_partial = false;  // write what is there even if jobs are missing (said in the summary)
};

struct MergeSummary {
  std::int64_t rows = 0, expected = 0;
  std::vector<std::string> missing;  // one line per incomplete shard
};

// Merges shard databases of one plan into `out` (created; must not hold rows). Throws robicp::Error,
// writing nothing, if the inputs hold different plans, a job id twice, or (unless allow_partial) miss
// jobs: the message names each incomplete shard, its pairs and how to rerun it.
MergeSummary merge_shards(const std::vector<std::string>& databases, const std::string& out, const MergeOptions& options = {});

}  // namespace robicp::study
