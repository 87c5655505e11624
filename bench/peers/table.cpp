// Statistics of one pair type's records, and the table in Markdown and CSV.
#include "table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace peers {

namespace {
constexpr double kFailMetres = 0.5, kFailDegrees = 10.0, kDeg = 180.0 / M_PI;

// Linear interpolation between order statistics; q in [0, 1].
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Row summarise_one(const Method& m, const std::vector<Record>& mine) {
  std::vector<double> t, r, ms, msf, its;
  size_t failures = 0;
  for (const Record& x : mine) {
    if (x.iterations >= 0) its.push_back(x.iterations);
    t.push_back(x.dt * 1000);
    r.push_back(x.dtheta * kDeg);
    ms.push_back(x.seconds * 1000);
    msf.push_back((x.seconds + x.filter_seconds) * 1000);
    failures += x.dt > kFailMetres || x.dtheta * kDeg > kFailDegrees;
  }
  Row row{m, quantile(t, 0.5), quantile(t, 0.9), quantile(r, 0.5), quantile(r, 0.9),
          mine.empty() ? NAN : static_cast<double>(failures) / static_cast<double>(mine.size()),
          quantile(ms, 0.5), quantile(msf, 0.5)};
  row.iterations = quantile(its, 0.5);
  row.n = mine.size();
  return row;
}

std::string num(double v, const char* format) {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

constexpr double kTieMetres = 1e-4;  // paired errors closer than this are a tie

// P(X >= k) for X ~ Binomial(n, 1/2): the sign test's one-sided p.
double sign_test(size_t k, size_t n) {
  double p = 0, term = std::pow(0.5, static_cast<double>(n));  // C(n, 0) / 2^n
  for (size_t i = 0; i <= n; ++i) {
    if (i >= k) p += term;
    term *= static_cast<double>(n - i) / static_cast<double>(i + 1);
  }
  return std::min(p, 1.0);
}

// robicp matched (`base`) against a peer row on the starts both ran.
void compare_paired(const std::vector<Record>& records, size_t base, Row& peer, size_t peer_row) {
  std::map<size_t, double> mine;
  for (const Record& r : records)
    if (r.row == base) mine[r.start] = r.dt;
  for (const Record& r : records) {
    if (r.row != peer_row || !mine.count(r.start)) continue;
    const double d = mine[r.start] - r.dt;
    if (std::abs(d) <= kTieMetres) ++peer.ties;
    else if (d < 0) ++peer.robicp_better;
    else ++peer.robicp_worse;
  }
  peer.p_robicp_worse = sign_test(peer.robicp_worse, peer.robicp_worse + peer.robicp_better);
}
}  // namespace

std::vector<Row> summarise(const std::vector<Method>& methods, const std::vector<Record>& records) {
  std::vector<Row> rows;
  for (size_t i = 0; i < methods.size(); ++i) {
    std::vector<Record> mine;
    for (const Record& r : records)
      if (r.row == i) mine.push_back(r);
    rows.push_back(summarise_one(methods[i], mine));
  }
  for (size_t i = 0; i < rows.size(); ++i)  // ratios and paired errors against robicp's rows of the family
    for (size_t b = 0; b < rows.size(); ++b) {
      Row& row = rows[i];
      const Row& base = rows[b];
      if (row.method.variant != Variant::Peer || base.method.family != row.method.family) continue;
      if (base.method.variant == Variant::Matched) {
        row.ratio = row.ms / base.ms;
        row.ratio_with_filter = row.ms / base.ms_with_filter;
        compare_paired(records, b, row, i);
      } else if (base.method.variant == Variant::Paper) {
        row.ratio_paper = row.ms / base.ms;
      }
    }
  return rows;
}

const char* label(const Method& m) {
  switch (m.variant) {
    case Variant::Paper: return "robicp paper";
    case Variant::Matched: return "robicp matched";
    case Variant::Peer: break;
  }
  return m.library.c_str();
}

namespace {
std::string paired(const Row& r) {
  return std::to_string(r.robicp_better) + "-" + std::to_string(r.robicp_worse) + "-" + std::to_string(r.ties);
}
}  // namespace

std::string markdown(const std::string& title, const std::vector<Row>& rows) {
  std::string out = "### " + title + "\n\n";
  out += "| family | library | settings | n | t med (mm) | t p90 (mm) | r med (deg) | r p90 (deg) | fail % "
         "| it med | ms med | ms med +filter | x matched | x matched+filter | x paper | matched better-worse-tie | p worse |\n";
  out += "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  char buf[512];
  for (const Row& r : rows) {
    const bool base = r.method.variant != Variant::Peer;
    std::snprintf(buf, sizeof buf,
                  "| %s | %s | %s | %zu | %.1f | %.1f | %.2f | %.2f | %.1f | %s | %.1f | %s | %s | %s | %s | %s | %s |\n",
                  r.method.family.c_str(), label(r.method), r.method.settings.c_str(), r.n, r.t_median, r.t_p90,
                  r.r_median, r.r_p90, 100 * r.failure_rate,
                  std::isnan(r.iterations) ? "-" : num(r.iterations, "%.0f").c_str(), r.ms, base ? num(r.ms_with_filter, "%.1f").c_str() : "-",
                  base ? "-" : num(r.ratio, "%.2f").c_str(), base ? "-" : num(r.ratio_with_filter, "%.2f").c_str(),
                  base ? "-" : num(r.ratio_paper, "%.2f").c_str(), base ? "-" : paired(r).c_str(),
                  base ? "-" : num(r.p_robicp_worse, "%.3f").c_str());
    out += buf;
  }
  return out;
}

std::string csv(const std::vector<Row>& rows) {
  std::string out = "family,library,settings,n,t_median_mm,t_p90_mm,r_median_deg,r_p90_deg,failure_rate,"
                    "iterations_median,ms_median,ms_median_with_robicp_filter,ratio_to_matched,ratio_to_matched_with_filter,ratio_to_paper,"
                    "matched_better,matched_worse,ties,p_matched_worse\n";
  char buf[512];
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf, "%s,%s,\"%s\",%zu,%.3f,%.3f,%.4f,%.4f,%.4f,%.1f,%.3f,%.3f,%.4f,%.4f,%.4f,%zu,%zu,%zu,%.4f\n",
                  r.method.family.c_str(), label(r.method), r.method.settings.c_str(), r.n, r.t_median, r.t_p90,
                  r.r_median, r.r_p90, r.failure_rate, r.iterations, r.ms, r.method.variant != Variant::Peer ? r.ms_with_filter : r.ms,
                  r.ratio, r.ratio_with_filter, r.ratio_paper, r.robicp_better, r.robicp_worse, r.ties, r.p_robicp_worse);
    out += buf;
  }
  return out;
}

}  // namespace peers
