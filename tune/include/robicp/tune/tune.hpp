#pragma once
// `robicp tune`: the paper's analysis on the user's own scans, within a budget, ending in two configs.
//
// Stages, each a study plan run into its own results database in OUT (the study's schema: `robicp report`
// reads them; each resumes after an interruption without repeating a row):
//   consensus      for a pair:REF,READ without a transform: the reference transform is a consensus of
//                  registrations from perturbed starts (consensus.hpp), written to OUT/consensus-K.txt; its
//                  share of agreeing runs goes into the databases' meta "reference" and report.md.
//   calibrate.db   (time budgets) 14 configurations evenly picked along the coarse grid on the first pair of
//                  each source, 2 starts: the wall time per registration on the threads used and the fixed
//                  cost of a stage.
//   coarse.db      the coarse grid (grid_refinement.hpp) over the pairs at the overlaps the sources offer,
//                  sized to half the budget left (budget.hpp; fewer pairs if a sequence offers fewer).
//   refine.db      each parametrized filter's grid refined around its valley (derived from coarse.db's rows),
//                  same pairs and starts, sized with the coarse stage's measured cost to the rest of it.
//   refine-2..4    more starts of the refined grid while the budget has room (3 % of a time budget, one
//                  start per configuration and pair of a count), sized with the previous stage's speed.
// A time budget is a hard stop: past it no new registration starts, the ones running finish, and the
// ranking uses what was stored. L1 is always run: it defines the flat valleys. The decisions (pairs,
// perturbations, refined grid, costs) are kept in OUT/tune-state.txt, so a resumed run replays them; a
// resumed run's time limit counts from its own start. Count budgets do not count the consensus runs.
// Outputs in OUT: best.yaml, robust.yaml (ranking.hpp), report.md with the ranked table and Fig. 2 style
// valley plots (fig2.png) of these rows.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "robicp/tune/budget.hpp"
#include "robicp/tune/ranking.hpp"

namespace robicp::tune {

struct TuneOptions {
  std::vector<std::string> sources;  // study sources (sim:ENV, eth:DIR, list:POSES, derived:CLOUD) and pair:REF,READ[,T]
  Budget budget;                     // default 10 minutes
  std::vector<std::string> filters;  // a subset of the paper's 14 names (L1 is added); empty = all
  std::string config;                // base pipeline YAML; empty = the paper's Table II
  std::string out = "tune";          // output folder
  int threads = 0;                   // 0 = all cores
  double max_translation = 1.0, max_angle_deg = 25.0;  // start perturbations (the paper's)
  double min_overlap = 0.4, max_overlap = 1.0;         // pairs of sequence sources
  std::string initial;               // pair sources without a transform: the consensus' start (4x4 file); "" = identity
  std::uint64_t seed = 1;
  bool progress = true;
  bool small_scans = false;          // simulator: coarse scans (tests)
  int sim_scans = 35;                // simulator: poses per environment
  std::int64_t max_jobs = -1;        // stop after this many new registrations (tests of resuming); -1 = none
  std::string gnuplot = "gnuplot";
};

// The reference transform each source's pairs were scored against.
struct ReferenceNote {
  std::string source;
  bool consensus = false;
  int agreeing = 0, total = 0;       // consensus only
  std::string text() const;          // "ground truth" / "consensus: 180 of 224 runs agree (80 %)"
};

struct TuneResult {
  bool complete = false;             // every stage ran (not interrupted, not cut by max_jobs)
  bool timed_out = false;            // a stage was cut by the time budget
  Ranking ranking;                   // empty filters if no row yet
  std::int64_t rows = 0, ran = 0;    // stored in all stages / run by this call
  double seconds = 0;                // wall time of this call
  std::vector<ReferenceNote> references;
  std::vector<std::string> files;    // written, relative to OUT
};

// Throws robicp::Error for a bad source, an OUT holding another tune, an unwritable OUT.
TuneResult run_tune(const TuneOptions& options, std::ostream& log);

}  // namespace robicp::tune
