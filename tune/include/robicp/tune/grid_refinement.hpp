#pragma once
// The two grids of `robicp tune`: a coarse one over the paper's ranges (one value per decade of Z1 u Z2 for
// the log-sampled filters, 5 values over the linear ranges, L1 and L2 once), then, from the coarse rows, a
// refined one per parametrized filter around its valley. The refined grid is a pure function of the rows,
// so a resumed run that has the same rows derives the same grid.
#include <vector>

#include "robicp/study/grid.hpp"
#include "robicp/study/results_db.hpp"

namespace robicp::tune {

// The paper's studied range of a filter's parameter ([1e-6, 100] for the log-sampled ones).
struct Range {
  double lo = 0, hi = 0;
  bool log = false;
};
Range parameter_range(const std::string& filter);

// 9 values (1e-6 ... 100) per log-sampled filter, 5 per linear one, L1 and L2: 98 configurations.
std::vector<study::FilterConfig> coarse_grid();

// For each parametrized filter with rows: `per_filter` new values evenly spaced (log or linear as the
// filter is sampled) strictly between the sampled neighbours of its valley (the flat valley of the
// all-pair median curve; the best sample alone when the valley is empty), clipped to the filter's range.
// Values already sampled are left out. Interleaved: every filter's first value (Table III's order), then
// every filter's second...: a stage cut by the time budget has refined all filters about as much.
std::vector<study::FilterConfig> refine_grid(const std::vector<study::Row>& rows, int per_filter = 7);

}  // namespace robicp::tune
