#include "robicp/study/report/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "robicp/error.hpp"
#include "robicp/pipeline/presets.hpp"

namespace robicp::study::report {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_parameter(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
bool in_environment(const Row& r, const std::string& env) { return env == kAll || r.environment == env; }

// Rows of one filter in one environment, by parameter (NaN first: std::map cannot key on NaN).
struct Groups {
  std::vector<const Row*> unparametrized;
  std::map<double, std::vector<const Row*>> by_parameter;
};
Groups group(const std::vector<Row>& rows, const std::string& filter, const std::string& env) {
  Groups g;
  for (const Row& r : rows)
    if (r.filter == filter && in_environment(r, env))
      (std::isnan(r.parameter) ? g.unparametrized : g.by_parameter[r.parameter]).push_back(&r);
  return g;
}

Sample sample_of(double parameter, const std::vector<const Row*>& rows) {
  std::vector<double> dt, dtheta;
  for (const Row* r : rows) {
    dt.push_back(usable_error(r->dt));
    dtheta.push_back(usable_error(r->dtheta));
  }
  return {parameter, median(dt), median(dtheta), rows.size()};
}

std::vector<double> errors(const std::vector<Row>& rows, const std::string& filter, double parameter,
                           const std::string& env, double Row::*field) {
  std::vector<double> out;
  for (const Row& r : rows)
    if (r.filter == filter && in_environment(r, env) && same_parameter(r.parameter, parameter))
      out.push_back(usable_error(r.*field));
  return out;
}

// Names of `present` in the order of `canonical`, then the others alphabetically (std::set order).
std::vector<std::string> ordered(const std::set<std::string>& present, const std::vector<std::string>& canonical) {
  std::vector<std::string> out;
  for (const auto& c : canonical)
    if (present.count(c)) out.push_back(c);
  for (const auto& p : present)
    if (std::find(canonical.begin(), canonical.end(), p) == canonical.end()) out.push_back(p);
  return out;
}
}  // namespace

double usable_error(double e) { return std::isfinite(e) ? e : std::numeric_limits<double>::infinity(); }

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at)), hi = static_cast<std::size_t>(std::ceil(at));
  if (lo == hi || v[lo] == v[hi]) return v[lo];  // also keeps inf + inf from giving NaN below
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<Sample> median_curve(const std::vector<Row>& rows, const std::string& filter, const std::string& env) {
  const Groups g = group(rows, filter, env);
  std::vector<Sample> curve;
  if (!g.unparametrized.empty()) curve.push_back(sample_of(kNaN, g.unparametrized));
  for (const auto& [p, rs] : g.by_parameter) curve.push_back(sample_of(p, rs));
  return curve;
}

Sample best_sample(const std::vector<Sample>& curve) {
  if (curve.empty()) throw Error("no sample to choose a best parameter from");
  // Strictly smaller wins, so the first (smallest parameter) of equal medians stays.
  return *std::min_element(curve.begin(), curve.end(),
                           [](const Sample& a, const Sample& b) { return a.median_dt < b.median_dt; });
}

bool Valley::contains(double parameter) const { return !empty && parameter >= lo && parameter <= hi; }

Valley flat_valley(const std::vector<Sample>& curve, double l1) {
  Valley v;
  if (curve.empty() || std::isnan(l1)) return v;
  const auto best = std::min_element(curve.begin(), curve.end(),
                                     [](const Sample& a, const Sample& b) { return a.median_dt < b.median_dt; });
  if (!(best->median_dt < l1)) return v;
  // Grow from the minimum while neighbours stay below L1: one valley, like the paper's "range".
  auto first = best, last = best;
  while (first != curve.begin() && std::prev(first)->median_dt < l1) --first;
  while (std::next(last) != curve.end() && std::next(last)->median_dt < l1) ++last;
  v.empty = false;
  v.lo = first->parameter;
  v.hi = last->parameter;
  return v;
}

bool is_robust(const std::vector<double>& best, const Valley& valley) {
  if (best.empty() || valley.empty) return false;
  return std::all_of(best.begin(), best.end(), [&](double p) { return valley.contains(p); });
}

std::vector<std::string> environments_of(const std::vector<Row>& rows) {
  std::set<std::string> present;
  for (const Row& r : rows) present.insert(r.environment);
  return ordered(present, {"structured", "semi-structured", "unstructured"});
}

std::vector<std::string> filters_of(const std::vector<Row>& rows) {
  std::set<std::string> present;
  for (const Row& r : rows) present.insert(r.filter);
  return ordered(present, paper_filter_names());
}

bool is_parametrized(const std::vector<Row>& rows, const std::string& filter) {
  return std::any_of(rows.begin(), rows.end(),
                     [&](const Row& r) { return r.filter == filter && !std::isnan(r.parameter); });
}

Spread spread(const std::vector<double>& v) {
  Spread s;
  s.count = v.size();
  if (v.empty()) return s;
  s.min = quantile(v, 0);
  s.p05 = quantile(v, 0.05);
  s.q1 = quantile(v, 0.25);
  s.median = quantile(v, 0.5);
  s.q3 = quantile(v, 0.75);
  s.p95 = quantile(v, 0.95);
  s.max = quantile(v, 1);
  return s;
}

std::vector<double> errors_dt(const std::vector<Row>& rows, const std::string& filter, double parameter,
                              const std::string& env) {
  return errors(rows, filter, parameter, env, &Row::dt);
}

std::vector<double> errors_dtheta(const std::vector<Row>& rows, const std::string& filter, double parameter,
                                  const std::string& env) {
  return errors(rows, filter, parameter, env, &Row::dtheta);
}

Table3 table3(const std::vector<Row>& rows) {
  Table3 t;
  t.environments = environments_of(rows);
  std::vector<std::string> columns = t.environments;
  columns.push_back(kAll);
  const auto all_median = [&](const std::string& f) {
    const auto c = median_curve(rows, f, kAll);
    return c.empty() ? kNaN : best_sample(c).median_dt;
  };
  t.l1_all_dt = all_median("L1");
  t.l2_all_dt = all_median("L2");

  for (const std::string& f : filters_of(rows)) {
    FilterResult fr;
    fr.filter = f;
    fr.parametrized = is_parametrized(rows, f);
    for (const std::string& env : columns) fr.curves[env] = median_curve(rows, f, env);
    if (fr.parametrized) fr.valley = flat_valley(fr.curves[kAll], t.l1_all_dt);
    std::vector<double> env_best;
    for (const std::string& env : columns) {
      Cell c;
      const auto& curve = fr.curves[env];
      if (!curve.empty()) {
        c.present = true;
        c.best = best_sample(curve);
        c.in_valley = fr.valley.contains(c.best.parameter);
        if (env != kAll) env_best.push_back(c.best.parameter);
      }
      fr.cells[env] = c;
    }
    fr.robust = fr.parametrized && is_robust(env_best, fr.valley);
    t.filters.push_back(std::move(fr));
  }

  for (const std::string& col : columns) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < t.filters.size(); ++i) {
      const Cell& c = t.filters[i].cells[col];
      if (c.present && c.best.median_dt < best) {
        best = c.best.median_dt;
        t.best_filter[col] = i;
      }
    }
  }
  return t;
}

std::vector<Distribution> distributions(const std::vector<Row>& rows, const Table3& t) {
  std::vector<Distribution> out;
  for (const std::string& env : t.environments)
    for (const FilterResult& fr : t.filters) {
      const Cell& c = fr.cells.at(env);
      if (!c.present) continue;
      out.push_back({env, fr.filter, c.best.parameter, spread(errors_dt(rows, fr.filter, c.best.parameter, env)),
                     spread(errors_dtheta(rows, fr.filter, c.best.parameter, env))});
    }
  return out;
}

}  // namespace robicp::study::report
