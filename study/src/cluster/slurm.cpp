#include "robicp/study/cluster/slurm.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "robicp/error.hpp"

namespace robicp::study {

namespace {
// Single-quoted for the shell.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Output {
  int status;
  std::string text;
};

Output run(const std::string& command) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw Error("cannot run: " + command);
  std::string text;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) text += buf.data();
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text};
}
}  // namespace

std::string array_spec(std::vector<int> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string s;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(ids[i]) + (j > i ? "-" + std::to_string(ids[j]) : "");
    i = j + 1;
  }
  return s;
}

std::string sbatch_script(const std::string& plan_path, const std::vector<int>& shards, const SlurmOptions& o) {
  if (shards.empty()) throw Error("sbatch script: no shard to run");
  const std::string plan = std::filesystem::absolute(plan_path).string();
  const std::string logs = (std::filesystem::path(plan).parent_path() / "logs").string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# robicp study: one array task per shard of " << plan << "\n"
    << "#SBATCH --job-name=" << o.job_name << "\n"
    << "#SBATCH --array=" << array_spec(shards) << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --requeue\n"  // preempted tasks come back and resume their shard
    << "#SBATCH --output=" << logs << "/shard-%a.out\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  s << "set -euo pipefail\n"
    << "exec " << quote(o.executable) << " study run --plan " << quote(plan)
    << " --shard \"$SLURM_ARRAY_TASK_ID\" --no-progress\n";
  return s.str();
}

std::string submit(const std::string& script_path) {
  const Output r = run("sbatch --parsable " + quote(script_path));
  if (r.status != 0) throw Error("sbatch failed (exit " + std::to_string(r.status) + "): " + r.text);
  std::string id = r.text.substr(0, r.text.find_first_of(";\n"));  // "123" or "123;cluster"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw Error("sbatch printed no job id: " + r.text);
  return id;
}

std::vector<int> active_tasks(const std::string& job_id) {
  const Output r = run("squeue --noheader --array --format=%K --jobs=" + quote(job_id));
  std::vector<int> ids;
  if (r.status != 0) return ids;
  std::istringstream in(r.text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.find_first_not_of("0123456789") == std::string::npos) ids.push_back(std::stoi(line));
  return ids;
}

}  // namespace robicp::study
