// `robicp tune`: the study's analysis on the user's own scans within a budget, ending in best.yaml and
// robust.yaml (the library is tune/).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "robicp/error.hpp"
#include "robicp/tune/tune.hpp"

namespace robicp::cli {

namespace {
struct TuneCliOptions {
  tune::TuneOptions run;
  std::string budget = "10m", perturbation;
};

// "0.3m,10deg" -> the start perturbation's maximum translation and angle.
void parse_perturbation(const std::string& text, tune::TuneOptions& o) {
  double m = 0, deg = 0;
  char rest[8] = "";
  if (std::sscanf(text.c_str(), "%lfm,%lfdeg%7s", &m, &deg, rest) != 2 || !(m >= 0) || !(deg >= 0))
    throw Error("bad --perturbation '" + text + "'; expected e.g. 0.3m,10deg");
  o.max_translation = m;
  o.max_angle_deg = deg;
}
}  // namespace

void add_tune_command(CLI::App& app) {
  auto o = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "The paper's analysis on your scans within a budget: a ranked table of the 14 outlier filters, report.md, "
              "best.yaml and robust.yaml (resumes)");
  cmd->add_option("source", o->run.sources,
                  "sources of scan pairs: list:POSES, eth:DIR, derived:CLOUD, sim:ENV, pair:REF,READ[,T.txt] "
                  "(T: reading -> reference, 4x4; without it the reference is a consensus of registrations)")
      ->required();
  cmd->add_option("--budget", o->budget, "a time (90s, 10m, 1h; the run ends within 10 % of it) or a number of registrations (2000)")
      ->capture_default_str();
  cmd->add_option("--filter,--filters", o->run.filters, "only these of the paper's filters (e.g. \"Cauchy MAD\"; L1 is always run); repeatable");
  cmd->add_option("--config", o->run.config, "base pipeline YAML (default: the paper's Table II)")->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", o->run.out, "output folder (stage databases, report.md, best.yaml, robust.yaml)")->capture_default_str();
  cmd->add_option("--threads,-j", o->run.threads, "worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--perturbation", o->perturbation, "maximum start perturbation, e.g. 0.3m,10deg (default: the paper's 1m,25deg)");
  cmd->add_option("--min-overlap", o->run.min_overlap, "sequence sources: smallest overlap of a pair")->capture_default_str();
  cmd->add_option("--max-overlap", o->run.max_overlap, "sequence sources: largest overlap of a pair")->capture_default_str();
  cmd->add_option("--initial", o->run.initial, "pair:REF,READ without a transform: the consensus' start, a 4x4 reading -> reference file (default: identity)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", o->run.seed, "seed of every random choice")->capture_default_str();
  cmd->add_flag("!--no-progress", o->run.progress, "no progress bar");
  cmd->add_flag("--small-scans", o->run.small_scans, "simulated sources: coarse scans (quick trials)");
  cmd->callback([o] {
    o->run.budget = tune::parse_budget(o->budget);
    if (!o->perturbation.empty()) parse_perturbation(o->perturbation, o->run);
    const tune::TuneResult r = tune::run_tune(o->run, std::cerr);
    if (r.rows == 0) throw Error("no registration ran within the budget " + o->run.budget.text());
    tune::print_ranking(r.ranking, std::cout);
    std::printf("%lld registrations (%lld run now) in %.1f s%s\n", static_cast<long long>(r.rows),
                static_cast<long long>(r.ran), r.seconds,
                r.complete ? "" : r.timed_out ? "; the budget cut the last stage" : "; not finished: run the same command again");
    for (const auto& f : r.files) std::printf("wrote %s/%s\n", o->run.out.c_str(), f.c_str());
  });
}

}  // namespace robicp::cli
