#pragma once
// The ranked table of `robicp tune` and its two recommendations, from the study's rows (every stage's rows
// together: same pairs, same starts) with the study's aggregate functions.
//   best   = the filter and parameter of lowest median translation error over all pairs;
//   robust = among the filters whose best median is within 20 % of that, the one whose flat valley (the
//            contiguous parameters around its minimum with a median below L1's, the paper's definition) is the
//            widest relative to its studied range; its parameter is the valley's sample nearest the valley's
//            centre (log centre for log-sampled filters) whose median is still within 20 %. The paper's safer
//            pick: a parameter that keeps working when the data change. Without any valley: robust = best.
// A registration fails when its error exceeds kFailureMeters or kFailureDegrees (or is not finite).
#include <ostream>
#include <string>
#include <vector>

#include "robicp/study/results_db.hpp"

namespace robicp::tune {

constexpr double kFailureMeters = 0.25, kFailureDegrees = 5.0;
constexpr double kRobustTolerance = 0.2;  // within 20 % of the best median

struct FilterRank {
  std::string filter;
  double parameter = 0;            // the best sample's (NaN for L1, L2)
  double median_dt = 0, p90_dt = 0;  // m, at the best parameter over all pairs and starts
  double median_dtheta = 0;        // rad
  double failure_rate = 0;         // share of the registrations at the best parameter that failed
  bool has_valley = false;
  double valley_lo = 0, valley_hi = 0;
  double valley_width = 0;         // decades for log-sampled filters, parameter units otherwise
  std::string width_unit;          // "decades", "m", "ratio", "" (no parameter)
  double relative_width = 0;       // valley_width / the width of the studied range, in [0, 1]
  double ms_per_registration = 0;  // mean of the filter's rows
  std::size_t count = 0;           // registrations at the best parameter
};

struct Pick {
  std::string filter;
  double parameter = 0;  // NaN for L1, L2
  double median_dt = 0;  // of that sample
};

struct Ranking {
  std::vector<FilterRank> filters;  // by increasing median error (then 90th percentile)
  Pick best, robust;
};

// Throws robicp::Error if `rows` is empty.
Ranking rank_filters(const std::vector<study::Row>& rows);

// The terminal table: rank, filter, best parameter, median and 90th-percentile error, failure rate,
// valley width, ms per registration; then the two picks.
void print_ranking(const Ranking& r, std::ostream& out);
// The same table in Markdown (report.md).
std::string ranking_markdown(const Ranking& r);

}  // namespace robicp::tune
