#pragma once
// A plan fixed in a file: every option of the study (YAML) and its split into shards of whole pairs, so a
// cluster's array tasks each run one shard with the same preprocessing sharing as a local run.
#include <string>
#include <vector>

#include "robicp/study/plan.hpp"

namespace robicp::study {

struct PlanFile {
  PlanOptions options;
  int shards = 1;
};

// The file's text (YAML) and back; parse errors name `where`, the line and the key.
std::string plan_yaml(const PlanFile& plan);
PlanFile parse_plan_yaml(const std::string& text, const std::string& where);
void write_plan_file(const std::string& path, const PlanFile& plan);
PlanFile read_plan_file(const std::string& path);

// Shard s of n holds a contiguous block of pairs; block sizes differ by at most one.
// Throws robicp::Error unless 1 <= shards <= pair_count and 0 <= shard < shards.
std::vector<int> shard_pairs(int pair_count, int shards, int shard);
int shard_of_pair(int pair_count, int shards, int pair);

// Where a shard's results go by default: "dir/name.yaml" -> "dir/name.shard-3.db".
std::string shard_db_path(const std::string& plan_path, int shard);

}  // namespace robicp::study
