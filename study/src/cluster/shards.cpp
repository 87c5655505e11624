#include "robicp/study/cluster/shards.hpp"

#include <filesystem>
#include <map>

#include "robicp/error.hpp"
#include "robicp/study/results_db.hpp"
#include "robicp/study/runners.hpp"

namespace robicp::study {

namespace {
std::string pair_range(const std::vector<int>& pairs) {
  return pairs.size() == 1 ? "pair " + std::to_string(pairs.front())
                           : "pairs " + std::to_string(pairs.front()) + "-" + std::to_string(pairs.back());
}

// A shard database's plan and shard, checked against the first one seen.
struct Input {
  std::string path, plan_text, plan_yaml, shard;
};

Input open_input(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such shard database");
  const ResultsDb db(path, ResultsDb::Mode::ReadOnly);
  Input in{path, db.meta("plan"), db.meta("plan_yaml"), db.meta("shard")};
  if (in.plan_text.empty() || in.plan_yaml.empty())
    throw Error(path + ": holds no plan (not written by `robicp study run`, or by a robicp older than shards)");
  return in;
}

// Every job id once: which input holds it (-1: none). Throws, naming the inputs, if two hold the same job.
std::vector<int> job_owners(const std::vector<Input>& inputs, const Plan& plan) {
  std::vector<int> owner(static_cast<size_t>(plan.size()), -1);
  std::vector<std::string> problems;
  for (size_t i = 0; i < inputs.size(); ++i) {
    std::int64_t dup = 0, first_dup = -1, other = -1;
    for (std::int64_t id : ResultsDb(inputs[i].path, ResultsDb::Mode::ReadOnly).done_ids()) {
      if (id < 0 || id >= plan.size()) throw Error(inputs[i].path + ": job " + std::to_string(id) + " is not in the plan");
      int& o = owner[static_cast<size_t>(id)];
      if (o >= 0 && dup++ == 0) first_dup = id, other = o;
      o = static_cast<int>(i);
    }
    if (dup > 0)
      problems.push_back(inputs[i].path + ": " + std::to_string(dup) + " job ids also in " +
                         inputs[static_cast<size_t>(other)].path + " (first: " + std::to_string(first_dup) + ")");
  }
  if (!problems.empty()) {
    std::string msg = "merge refused: duplicated jobs";
    for (const auto& p : problems) msg += "\n  " + p;
    throw Error(msg);
  }
  return owner;
}

// The shards whose jobs are not all in `owner`, each with the command that completes it.
std::vector<std::string> missing_shards(const std::vector<Input>& inputs, const PlanFile& pf, const Plan& plan,
                                        const std::vector<int>& owner) {
  std::vector<std::string> missing;
  for (int s = 0; s < pf.shards; ++s) {
    const std::vector<int> pairs = shard_pairs(plan.pair_count(), pf.shards, s);
    const std::int64_t first = plan.job_id({pairs.front(), 0, 0}), end = first + static_cast<std::int64_t>(pairs.size()) * plan.jobs_per_pair();
    std::int64_t present = 0;
    for (std::int64_t id = first; id < end; ++id) present += owner[static_cast<size_t>(id)] >= 0;
    if (present == end - first) continue;
    std::string who = "no database given for it";
    for (const Input& in : inputs)
      if (in.shard == std::to_string(s) + "/" + std::to_string(pf.shards)) who = in.path + " is incomplete";
    missing.push_back("shard " + std::to_string(s) + " of " + std::to_string(pf.shards) + " (" + pair_range(pairs) + "): " +
                          std::to_string(present) + " of " + std::to_string(end - first) + " jobs; " + who +
                          " (rerun: robicp study run --plan PLAN --shard " + std::to_string(s) + ")");
  }
  return missing;
}
}  // namespace

std::vector<ShardStatus> shard_status(const std::string& plan_path) {
  const PlanFile pf = read_plan_file(plan_path);
  const Plan plan(pf.options);
  std::vector<ShardStatus> out;
  for (int s = 0; s < pf.shards; ++s) {
    ShardStatus st;
    st.shard = s;
    st.pairs = shard_pairs(plan.pair_count(), pf.shards, s);
    st.database = shard_db_path(plan_path, s);
    st.total = static_cast<std::int64_t>(st.pairs.size()) * plan.jobs_per_pair();
    std::error_code ec;
    st.exists = std::filesystem::is_regular_file(st.database, ec);
    if (st.exists) {
      try {
        const ResultsDb db(st.database, ResultsDb::Mode::ReadOnly);
        if (db.meta("plan") != plan.to_text()) st.error = "holds another plan";
        else st.done = db.count();
      } catch (const Error& e) {
        st.error = e.what();
      }
    }
    out.push_back(std::move(st));
  }
  return out;
}

MergeSummary merge_shards(const std::vector<std::string>& databases, const std::string& out, const MergeOptions& options) {
  if (databases.empty()) throw Error("merge: no shard database given");
  std::vector<Input> inputs;
  for (const auto& path : databases) {
    inputs.push_back(open_input(path));
    const Input& first = inputs.front();
    if (inputs.back().plan_text != first.plan_text || inputs.back().plan_yaml != first.plan_yaml)
      throw Error(path + ": holds another plan than " + first.path + "; merge only the shards of one plan");
  }
  const PlanFile pf = parse_plan_yaml(inputs.front().plan_yaml, inputs.front().path + " (stored plan)");
  const Plan plan(pf.options);

  const std::vector<int> owner = job_owners(inputs, plan);
  MergeSummary sum;
  sum.expected = plan.size();
  sum.missing = missing_shards(inputs, pf, plan, owner);
  if (!sum.missing.empty() && !options.allow_partial) {
    std::string msg = "merge refused: the plan's jobs are not all there (--allow-partial to merge anyway)";
    for (const auto& m : sum.missing) msg += "\n  " + m;
    throw Error(msg);
  }

  ResultsDb db(out);
  const Runner writer(db, "study merge");  // refuses if a run or a merge writes `out`; keeps them off meanwhile
  if (db.count() > 0) throw Error(out + ": already holds results; merge into a new file");
  db.set_meta("plan", inputs.front().plan_text);
  db.set_meta("plan_yaml", inputs.front().plan_yaml);
  db.set_meta("shard", sum.missing.empty() ? "all" : "partial");
  for (const Input& in : inputs) db.copy_rows_from(in.path);
  sum.rows = db.count();
  return sum;
}

}  // namespace robicp::study
