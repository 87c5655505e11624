#include "robicp/tune/grid_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robicp/study/report/aggregate.hpp"

namespace robicp::tune {

using study::FilterConfig;
namespace rp = study::report;

Range parameter_range(const std::string& filter) {  // as study::paper_grid samples them
  if (filter == "Max. Dist.") return {0.1, 2.0, false};
  if (filter == "Trim") return {1e-6, 1.0, false};
  if (filter == "Var. Trim.") return {0.8, 5.0, false};
  return {1e-6, 100.0, true};
}

std::vector<FilterConfig> coarse_grid() {
  std::vector<FilterConfig> out;
  for (const FilterConfig& c : study::paper_grid(study::GridSize{1, 1, 1})) {
    if (std::isnan(c.parameter)) {
      out.push_back(c);
      continue;
    }
    if (out.back().filter == c.filter) continue;  // one entry per filter (Z1 and Z2 give two)
    const Range r = parameter_range(c.filter);
    for (double v : r.log ? study::log_grid(r.lo, r.hi, 9, true) : study::linear_grid(r.lo, r.hi, 5))
      out.push_back({c.filter, v});
  }
  return out;
}

namespace {
// The sampled parameters just outside [lo, hi] (the range's ends when there is none).
std::pair<double, double> neighbours(const std::vector<rp::Sample>& curve, double lo, double hi, const Range& r) {
  double below = r.lo, above = r.hi;
  bool above_found = false;
  for (const rp::Sample& s : curve) {  // by increasing parameter
    if (s.parameter < lo) below = s.parameter;
    if (s.parameter > hi && !above_found) above = s.parameter, above_found = true;
  }
  return {std::max(below, r.lo), std::min(above, r.hi)};
}

// n values strictly inside (a, b), evenly spaced on the filter's scale.
std::vector<double> inside(double a, double b, int n, bool log) {
  std::vector<double> v = log ? study::log_grid(a, b, n + 2, true) : study::linear_grid(a, b, n + 2);
  return std::vector<double>(v.begin() + 1, v.end() - 1);
}

// Round-robin over the filters (each filter's first value, then each one's second...), so that a stage cut
// by the time budget has refined every filter about as much.
std::vector<FilterConfig> interleaved(const std::vector<std::vector<FilterConfig>>& per_filter) {
  std::vector<FilterConfig> out;
  for (std::size_t i = 0, added = 1; added; ++i) {
    added = 0;
    for (const auto& values : per_filter)
      if (i < values.size()) out.push_back(values[i]), ++added;
  }
  return out;
}
}  // namespace

std::vector<FilterConfig> refine_grid(const std::vector<study::Row>& rows, int per_filter) {
  const std::vector<rp::Sample> l1 = rp::median_curve(rows, "L1", rp::kAll);
  const double l1_dt = l1.empty() ? std::numeric_limits<double>::quiet_NaN() : l1.front().median_dt;
  std::vector<std::vector<FilterConfig>> out;
  for (const std::string& f : rp::filters_of(rows)) {
    if (!rp::is_parametrized(rows, f)) continue;
    out.emplace_back();
    const std::vector<rp::Sample> curve = rp::median_curve(rows, f, rp::kAll);
    const rp::Sample best = rp::best_sample(curve);
    const rp::Valley valley = rp::flat_valley(curve, l1_dt);
    const Range r = parameter_range(f);
    const double lo = valley.empty ? best.parameter : std::min(valley.lo, best.parameter);
    const double hi = valley.empty ? best.parameter : std::max(valley.hi, best.parameter);
    const auto [a, b] = neighbours(curve, lo, hi, r);
    if (!(a < b)) continue;
    for (double v : inside(a, b, per_filter, r.log)) {
      bool sampled = false;
      for (const rp::Sample& s : curve) sampled |= std::abs(s.parameter - v) <= 1e-12 * std::abs(v);
      if (!sampled) out.back().push_back({f, v});
    }
  }
  return interleaved(out);
}

}  // namespace robicp::tune
