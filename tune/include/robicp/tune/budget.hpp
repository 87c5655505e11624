#pragma once
// The budget of `robicp tune`: a time ("10m", "90s", "1h", measured on the clock, the run ending within
// +-10 % of it) or a number of registrations ("2000", an upper bound of the rows stored). And how a stage
// (a plan of pairs x configurations x perturbations) is sized to fit its share of it.
#include <cstdint>
#include <string>

namespace robicp::tune {

struct Budget {
  bool is_time = true;
  double seconds = 600;               // a time budget
  std::int64_t registrations = 0;     // a count budget
  std::string text() const;           // "10m00s", "2000 registrations"
};

// "10m", "90s", "1h", "1.5h" (times) or "2000" (a count). Throws robicp::Error naming the format.
Budget parse_budget(const std::string& text);

// The cost model of one stage, measured by a calibration (or the previous stage): a fixed cost (pairs
// resolved and preprocessed, databases opened) plus a wall time per registration on the threads used.
struct Cost {
  double overhead_seconds = 0;
  double seconds_per_registration = 0;
  // Registrations that fit in `seconds` (0 if none).
  std::int64_t registrations_in(double seconds) const;
};

// Pairs per sequence source and perturbations per pair for a stage of `configs` configurations that
// should take about `registrations`: with enough room the paper's 12 pairs per sequence, at least 4
// perturbations before a sequence gives more pairs, at most the paper's 128 perturbations; never below 1.
struct StageSize {
  int pairs = 1;          // per sequence source (a pair:... source always gives one)
  int perturbations = 1;
  std::int64_t jobs(int configs, int sequence_sources, int pair_sources) const;
};
StageSize size_stage(std::int64_t registrations, int configs, int sequence_sources, int pair_sources);
// Perturbations for a stage of `configs` over fixed pairs (the refined stage keeps the coarse pairs).
int perturbations_for(std::int64_t registrations, int configs, int total_pairs);

}  // namespace robicp::tune
