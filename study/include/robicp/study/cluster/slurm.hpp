#pragma once
// The study on a Slurm cluster, with Slurm's own mechanisms: one job array, a task per shard, each task
// `robicp study run --plan P --shard $SLURM_ARRAY_TASK_ID` (resumable, so a requeued task continues).
#include <string>
#include <vector>

namespace robicp::study {

struct SlurmOptions {
  std::string partition, time, mem, account;  // #SBATCH lines; empty = the cluster's defaults
  int cpus_per_task = 2;                      // the task's threads follow $SLURM_CPUS_PER_TASK
  std::string job_name = "robicp-study";
  std::string executable;                     // robicp to run (absolute path)
};

// "0-3", "1,4-6": Slurm's --array syntax for sorted task ids.
std::string array_spec(std::vector<int> ids);

// The sbatch script: an array over `shards` running each shard of the plan file. Logs go next to it.
std::string sbatch_script(const std::string& plan_path, const std::vector<int>& shards, const SlurmOptions& options);

// Runs `sbatch --parsable SCRIPT`; returns the job id, or throws robicp::Error with sbatch's output.
std::string submit(const std::string& script_path);

// Array task ids of `job_id` still pending or running (squeue); empty if squeue is absent or the job is gone.
std::vector<int> active_tasks(const std::string& job_id);

}  // namespace robicp::study
