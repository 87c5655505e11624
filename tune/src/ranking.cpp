#include "robicp/tune/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "robicp/error.hpp"
#include "robicp/study/report/aggregate.hpp"
#include "robicp/tune/grid_refinement.hpp"

namespace robicp::tune {

namespace rp = study::report;
using study::Row;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_parameter(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

double failure_rate(const std::vector<Row>& rows, const std::string& f, double parameter) {
  std::size_t n = 0, failed = 0;
  for (const Row& r : rows) {
    if (r.filter != f || !same_parameter(r.parameter, parameter)) continue;
    ++n;
    const double dt = rp::usable_error(r.dt), dtheta = rp::usable_error(r.dtheta);
    failed += dt > kFailureMeters || dtheta > kFailureDegrees * M_PI / 180;
  }
  return n ? double(failed) / n : 0;
}

double mean_ms(const std::vector<Row>& rows, const std::string& f) {
  double sum = 0;
  std::size_t n = 0;
  for (const Row& r : rows)
    if (r.filter == f) sum += r.seconds, ++n;
  return n ? 1000 * sum / n : 0;
}

// The valley's width on the filter's scale and relative to its studied range.
void set_valley(FilterRank& fr, const rp::Valley& v) {
  if (v.empty || std::isnan(fr.parameter)) return;
  const Range r = parameter_range(fr.filter);
  fr.has_valley = true;
  fr.valley_lo = v.lo, fr.valley_hi = v.hi;
  fr.valley_width = r.log ? std::log10(v.hi / v.lo) : v.hi - v.lo;
  fr.relative_width = fr.valley_width / (r.log ? std::log10(r.hi / r.lo) : r.hi - r.lo);
  fr.width_unit = r.log ? "decades" : fr.filter == "Max. Dist." ? "m" : "ratio";
}

FilterRank rank_one(const std::vector<Row>& rows, const std::string& f, double l1_dt) {
  const std::vector<rp::Sample> curve = rp::median_curve(rows, f, rp::kAll);
  const rp::Sample best = rp::best_sample(curve);
  FilterRank fr;
  fr.filter = f;
  fr.parameter = best.parameter;
  fr.median_dt = best.median_dt;
  fr.median_dtheta = best.median_dtheta;
  fr.p90_dt = rp::quantile(rp::errors_dt(rows, f, best.parameter, rp::kAll), 0.9);
  fr.failure_rate = failure_rate(rows, f, best.parameter);
  fr.ms_per_registration = mean_ms(rows, f);
  fr.count = best.count;
  if (rp::is_parametrized(rows, f)) set_valley(fr, rp::flat_valley(curve, l1_dt));
  return fr;
}

// The valley sample nearest the valley's centre whose median is within the tolerance of `limit`.
Pick centre_of(const std::vector<Row>& rows, const FilterRank& fr, double limit) {
  const bool log = parameter_range(fr.filter).log;
  const double centre = log ? std::sqrt(fr.valley_lo * fr.valley_hi) : (fr.valley_lo + fr.valley_hi) / 2;
  Pick p{fr.filter, fr.parameter, fr.median_dt};
  double nearest = std::numeric_limits<double>::infinity();
  for (const rp::Sample& s : rp::median_curve(rows, fr.filter, rp::kAll)) {
    if (s.parameter < fr.valley_lo || s.parameter > fr.valley_hi || !(s.median_dt <= limit)) continue;
    const double d = log ? std::abs(std::log(s.parameter / centre)) : std::abs(s.parameter - centre);
    if (d < nearest) nearest = d, p = {fr.filter, s.parameter, s.median_dt};
  }
  return p;
}

Pick robust_pick(const std::vector<Row>& rows, const Ranking& r) {
  const double limit = (1 + kRobustTolerance) * r.best.median_dt;
  const FilterRank* widest = nullptr;
  for (const FilterRank& fr : r.filters)
    if (fr.has_valley && fr.median_dt <= limit && (!widest || fr.relative_width > widest->relative_width)) widest = &fr;
  return widest ? centre_of(rows, *widest, limit) : r.best;
}
}  // namespace

Ranking rank_filters(const std::vector<Row>& rows) {
  if (rows.empty()) throw Error("no registration to rank");
  const std::vector<rp::Sample> l1 = rp::median_curve(rows, "L1", rp::kAll);
  const double l1_dt = l1.empty() ? kNaN : l1.front().median_dt;
  Ranking r;
  for (const std::string& f : rp::filters_of(rows)) r.filters.push_back(rank_one(rows, f, l1_dt));
  std::stable_sort(r.filters.begin(), r.filters.end(), [](const FilterRank& a, const FilterRank& b) {
    const double ea = rp::usable_error(a.median_dt), eb = rp::usable_error(b.median_dt);
    return ea != eb ? ea < eb : rp::usable_error(a.p90_dt) < rp::usable_error(b.p90_dt);
  });
  const FilterRank& top = r.filters.front();
  r.best = {top.filter, top.parameter, top.median_dt};
  r.robust = robust_pick(rows, r);
  return r;
}

namespace {
std::string number(double v, const char* format = "%.4g") {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::vector<std::string> cells(const FilterRank& f, std::size_t rank) {
  const std::string width = !f.width_unit.empty() && f.has_valley ? number(f.valley_width, "%.2f") + " " + f.width_unit
                            : std::isnan(f.parameter) ? "-" : "none";
  return {std::to_string(rank), f.filter, number(f.parameter), number(1000 * f.median_dt, "%.1f"),
          number(1000 * f.p90_dt, "%.1f"), number(100 * f.failure_rate, "%.1f%%"), width,
          number(f.ms_per_registration, "%.1f")};
}

const std::vector<std::string> kHeader = {"#", "filter", "best parameter", "median (mm)", "p90 (mm)", "failures",
                                          "valley width", "ms/reg"};

std::string pick_text(const Pick& p) {
  return p.filter + (std::isnan(p.parameter) ? "" : " at " + number(p.parameter)) + " (median " +
         number(1000 * p.median_dt, "%.1f") + " mm)";
}
}  // namespace

void print_ranking(const Ranking& r, std::ostream& out) {
  std::vector<std::vector<std::string>> table = {kHeader};
  for (std::size_t i = 0; i < r.filters.size(); ++i) table.push_back(cells(r.filters[i], i + 1));
  std::vector<std::size_t> w(kHeader.size(), 0);
  for (const auto& row : table)
    for (std::size_t c = 0; c < row.size(); ++c) w[c] = std::max(w[c], row[c].size());
  for (const auto& row : table) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(w[c] - row[c].size(), ' ');
      out << (c < 2 ? row[c] + pad : pad + row[c]) << (c + 1 < row.size() ? "  " : "\n");
    }
  }
  out << "best:   " << pick_text(r.best) << "\nrobust: " << pick_text(r.robust) << "\n";
}

std::string ranking_markdown(const Ranking& r) {
  std::string s;
  const auto line = [&](const std::vector<std::string>& row) {
    for (const auto& c : row) s += "| " + c + " ";
    s += "|\n";
  };
  line(kHeader);
  line(std::vector<std::string>(kHeader.size(), "---"));
  for (std::size_t i = 0; i < r.filters.size(); ++i) line(cells(r.filters[i], i + 1));
  s += "\n- **best**: " + pick_text(r.best) + "\n- **robust**: " + pick_text(r.robust) + "\n";
  return s;
}

}  // namespace robicp::tune
