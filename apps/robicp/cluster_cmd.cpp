// `robicp study slurm|status|merge`: the study as a Slurm job array, watched and merged.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "robicp/error.hpp"
#include "robicp/study/cluster/shards.hpp"
#include "robicp/study/cluster/slurm.hpp"

namespace robicp::cli {

namespace {
struct ClusterOptions {
  std::string plan, script, out;
  study::SlurmOptions slurm;
  bool submit = false, resubmit_failed = false, allow_partial = false;
  std::vector<std::string> databases;
};

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("robicp") : p.string();
}

// Submitted job ids, one "JOBID SHARDS" line each, next to the plan: what --resubmit-failed checks.
std::string jobs_log(const std::string& plan) { return plan + ".jobs"; }

std::vector<std::string> submitted_jobs(const std::string& plan) {
  std::ifstream in(jobs_log(plan));
  std::vector<std::string> ids;
  for (std::string id, shards; in >> id >> shards;) ids.push_back(id);
  return ids;
}

// Shards to (re)submit: all, or those neither complete nor pending/running under an earlier submission.
std::vector<int> shards_to_run(const ClusterOptions& o) {
  const auto status = study::shard_status(o.plan);
  std::vector<int> active;
  if (o.resubmit_failed)
    for (const auto& id : submitted_jobs(o.plan))
      for (int t : study::active_tasks(id)) active.push_back(t);
  std::vector<int> shards;
  for (const auto& st : status) {
    if (!o.resubmit_failed) shards.push_back(st.shard);
    else if (!st.complete() && std::find(active.begin(), active.end(), st.shard) == active.end()) shards.push_back(st.shard);
  }
  return shards;
}

void slurm(const ClusterOptions& o) {
  const std::vector<int> shards = shards_to_run(o);
  if (shards.empty()) {
    std::printf("nothing to submit: every shard is complete or still queued\n");
    return;
  }
  study::SlurmOptions so = o.slurm;
  so.executable = self_path();
  const std::filesystem::path script =
      o.script.empty() ? std::filesystem::path(o.plan).replace_extension(".sbatch") : std::filesystem::path(o.script);
  std::filesystem::create_directories(std::filesystem::absolute(o.plan).parent_path() / "logs");
  {
    std::ofstream f(script);
    f << study::sbatch_script(o.plan, shards, so);
    if (!f.flush()) throw FileError(script.string(), "write", "cannot write the sbatch script");
  }
  std::printf("wrote %s: array %s (%zu tasks)\n", script.c_str(), study::array_spec(shards).c_str(), shards.size());
  if (!o.submit) {
    std::printf("submit with: sbatch %s   (or run again with --submit)\n", script.c_str());
    return;
  }
  const std::string id = study::submit(script.string());
  std::ofstream(jobs_log(o.plan), std::ios::app) << id << " " << study::array_spec(shards) << "\n";
  std::printf("submitted job %s\n", id.c_str());
}

void status(const ClusterOptions& o) {
  std::int64_t done = 0, total = 0;
  int complete = 0;
  for (const auto& st : study::shard_status(o.plan)) {
    const char* state = !st.exists ? "missing" : !st.error.empty() ? "error" : st.complete() ? "done" : "incomplete";
    std::printf("shard %3d  pairs %d-%d  %8lld / %-8lld  %-10s  %s%s%s\n", st.shard, st.pairs.front(), st.pairs.back(),
                static_cast<long long>(st.done), static_cast<long long>(st.total), state, st.database.c_str(),
                st.error.empty() ? "" : ": ", st.error.c_str());
    done += st.done;
    total += st.total;
    complete += st.complete();
  }
  std::printf("%lld of %lld registrations; %d shards done\n", static_cast<long long>(done), static_cast<long long>(total), complete);
}

void merge(const ClusterOptions& o) {
  study::MergeOptions mo;
  mo.allow_partial = o.allow_partial;
  const study::MergeSummary s = study::merge_shards(o.databases, o.out, mo);
  for (const auto& m : s.missing) std::printf("PARTIAL: %s\n", m.c_str());
  std::printf("merged %lld of %lld registrations from %zu databases into %s\n", static_cast<long long>(s.rows),
              static_cast<long long>(s.expected), o.databases.size(), o.out.c_str());
}
}  // namespace

void add_cluster_commands(CLI::App& study) {
  auto o = std::make_shared<ClusterOptions>();
  CLI::App* sl = study.add_subcommand("slurm", "Write (and --submit) an sbatch job array: one task per shard of a plan file");
  sl->add_option("--plan", o->plan, "plan file from `study plan --shards N --out P`")->required()->check(CLI::ExistingFile);
  sl->add_option("--partition", o->slurm.partition, "#SBATCH --partition");
  sl->add_option("--time", o->slurm.time, "#SBATCH --time per shard, e.g. 04:00:00");
  sl->add_option("--mem", o->slurm.mem, "#SBATCH --mem, e.g. 4G");
  sl->add_option("--cpus-per-task", o->slurm.cpus_per_task, "#SBATCH --cpus-per-task (the threads of each shard)")->capture_default_str();
  sl->add_option("--account", o->slurm.account, "#SBATCH --account");
  sl->add_option("--script", o->script, "where to write the script (default: the plan's name with .sbatch)");
  sl->add_flag("--submit", o->submit, "submit it with sbatch and print the job id");
  sl->add_flag("--resubmit-failed", o->resubmit_failed, "only the shards that are incomplete and no longer queued or running");
  sl->callback([o] { slurm(*o); });

  CLI::App* st = study.add_subcommand("status", "Per shard of a plan file: done / total, missing or failed shards");
  st->add_option("--plan", o->plan, "plan file")->required()->check(CLI::ExistingFile);
  st->callback([o] { status(*o); });

  CLI::App* mg = study.add_subcommand("merge", "Merge shard databases into one, checking that every job of the plan is there once");
  mg->add_option("databases", o->databases, "shard databases")->required();
  mg->add_option("--out,-o", o->out, "merged database (new file)")->required();
  mg->add_flag("--allow-partial", o->allow_partial, "merge even if jobs are missing (listed)");
  mg->callback([o] { merge(*o); });
}

}  // namespace robicp::cli
