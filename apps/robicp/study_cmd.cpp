// `robicp study plan|run`: the paper's experiment on the built-in simulator or the user's scans.
// The cluster sub-commands (slurm, status, merge) are in cluster_cmd.cpp.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "robicp/error.hpp"
#include "robicp/study/cluster/plan_file.hpp"
#include "robicp/study/plan.hpp"
#include "robicp/study/runner.hpp"

namespace robicp::cli {

namespace {
struct StudyOptions {
  std::string preset = "quick";
  std::vector<std::string> sources, filters;
  int pairs = -1, perturbations = -1;
  std::string config;
  std::uint64_t seed = 1;
  int shards = 1;
  std::string out, plan_file;
  int shard = -1;
  study::RunOptions run;
};

// Options that define a plan, which --plan fixes instead.
const char* const kPlanOptions[] = {"--preset", "--source", "--filter", "--pairs", "--perturbations", "--config", "--seed"};

// The preset, then the options given on the command line on top of it.
study::Plan make_plan(const StudyOptions& o) {
  study::PlanOptions p = study::preset(o.preset);
  if (!o.sources.empty()) p.sources = o.sources;
  if (!o.filters.empty()) p.filters = o.filters;
  if (o.pairs > 0) p.pairs = o.pairs;
  if (o.perturbations > 0) p.perturbations = o.perturbations;
  if (!o.config.empty()) p.config = o.config;
  p.seed = o.seed;
  return study::Plan(p);
}

void add_plan_options(CLI::App* cmd, StudyOptions& o) {
  cmd->add_option("--preset", o.preset, "smoke (~1 min), quick (~6 min on 2 cores), paper (2 359 296 registrations)")
      ->check(CLI::IsMember({"smoke", "quick", "paper"}))->capture_default_str();
  cmd->add_option("--source", o.sources, "sim:ENV (structured, semi-structured, unstructured), eth:DIR, list:POSEFILE, derived:CLOUD, pair:REF,READ,T.txt; repeatable");
  cmd->add_option("--filter", o.filters, "only these of the paper's filters (e.g. \"Cauchy MAD\"); repeatable");
  cmd->add_option("--pairs", o.pairs, "pairs per source (overlaps spread over 40-100 %)");
  cmd->add_option("--perturbations", o.perturbations, "random initial perturbations per pair and configuration");
  cmd->add_option("--config", o.config, "pipeline YAML (default: the paper's Table II)")->check(CLI::ExistingFile);
  cmd->add_option("--seed", o.seed, "seed of every random choice of the study")->capture_default_str();
}

void print_plan(const study::Plan& plan) {
  const auto& o = plan.options();
  std::printf("%s", plan.to_text().c_str());
  std::printf("%zu sources x %d pairs x %zu filter configurations x %d perturbations = %lld registrations\n",
              o.sources.size(), o.pairs, plan.configs().size(), o.perturbations, static_cast<long long>(plan.size()));
}
}  // namespace

void add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* study = app.add_subcommand("study", "The paper's study: plan and run registrations over filters x parameters x pairs x perturbations");
  study->require_subcommand(1);

  CLI::App* plan = study->add_subcommand("plan", "Print the plan and its number of registrations");
  add_plan_options(plan, *o);
  plan->add_option("--shards", o->shards, "split into this many shards of whole pairs (for `study slurm`)")->capture_default_str();
  plan->add_option("--out,-o", o->out, "write the plan file (YAML) for `study run --plan`, `study slurm`");
  plan->callback([o] {
    const study::Plan plan = make_plan(*o);
    print_plan(plan);
    study::shard_pairs(plan.pair_count(), o->shards, 0);  // validates --shards
    if (o->out.empty()) return;
    study::write_plan_file(o->out, study::PlanFile{plan.options(), o->shards});
    std::printf("wrote %s: %d shards of about %lld registrations\n", o->out.c_str(), o->shards,
                static_cast<long long>(plan.size() / o->shards));
  });

  CLI::App* run = study->add_subcommand("run", "Run the plan on local cores into a SQLite database (resumes)");
  add_plan_options(run, *o);
  run->add_option("--plan", o->plan_file, "run this plan file (from `study plan --out`) instead of plan options")->check(CLI::ExistingFile);
  run->add_option("--shard", o->shard, "run only this shard of the plan file (default database: next to the plan)");
  run->add_option("--db", o->run.database, "results database (created, or continued)");
  run->add_option("--threads,-j", o->run.threads, "worker threads (0 = all cores)")->capture_default_str();
  run->add_flag("!--no-progress", o->run.progress, "no progress bar");
  run->callback([o, run] {
    std::unique_ptr<study::Plan> plan_ptr;
    if (!o->plan_file.empty()) {
      for (const char* opt : kPlanOptions)
        if (run->count(opt) > 0) throw Error(std::string("--plan fixes the plan: drop ") + opt);
      const study::PlanFile pf = study::read_plan_file(o->plan_file);
      plan_ptr = std::make_unique<study::Plan>(pf.options);
      if (o->shard >= 0) {
        o->run.shard = o->shard;
        o->run.shards = pf.shards;
        study::shard_pairs(plan_ptr->pair_count(), pf.shards, o->shard);  // validates --shard
        if (o->run.database.empty()) o->run.database = study::shard_db_path(o->plan_file, o->shard);
      }
    } else {
      if (o->shard >= 0) throw Error("--shard needs --plan (a plan file split into shards by `study plan --shards N --out P`)");
      plan_ptr = std::make_unique<study::Plan>(make_plan(*o));
    }
    if (o->run.database.empty()) throw Error("--db is required (or --plan with --shard)");
    const study::Plan& plan = *plan_ptr;
    print_plan(plan);
    const study::RunSummary s = study::run_study(plan, o->run);
    std::printf("ran %lld registrations in %.1f s (%.1f/s); %lld were already in %s", static_cast<long long>(s.ran),
                s.seconds, s.seconds > 0 ? s.ran / s.seconds : 0.0, static_cast<long long>(s.already), o->run.database.c_str());
    if (s.others > 0) std::printf("; %lld were run by other processes on it", static_cast<long long>(s.others));
    std::printf("; %lld of %lld done\n", static_cast<long long>(s.already + s.ran + s.others), static_cast<long long>(s.total));
    for (const auto& r : s.still_running) std::printf("still running on the database: %s\n", r.c_str());
  });

  add_cluster_commands(*study);
}

}  // namespace robicp::cli
