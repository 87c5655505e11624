#include "robicp/study/report/report.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "robicp/error.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/study/report/aggregate.hpp"
#include "robicp/study/report/figures.hpp"
#include "robicp/study/report/table.hpp"
#include "robicp/study/report/toy.hpp"
#include "robicp/study/cluster/plan_file.hpp"
#include "robicp/study/plan.hpp"
#include "robicp/study/results_db.hpp"
#include "robicp/study/runners.hpp"
#include "robicp/support/gnuplot.hpp"

namespace robicp::study::report {

namespace fs = std::filesystem;

namespace {
// The rows, or an error naming the file (read-only: a report never creates or changes a database). What a
// run commits while the report reads is left for the next report.
struct Loaded {
  std::vector<Row> rows;
  std::string partial;  // "" if every job of the database's plan (or shard) is there
};

// "partial: 208 of 576 registrations; a run is writing this database (...)", or "".
std::string partial_note(const ResultsDb& db, std::size_t rows) {
  const std::string yaml = db.meta("plan_yaml"), shard = db.meta("shard");
  std::int64_t expected = -1;
  if (!yaml.empty()) {
    const PlanFile pf = parse_plan_yaml(yaml, db.path() + " (stored plan)");
    const Plan plan(pf.options);
    expected = plan.size();
    const auto slash = shard.find('/');
    if (slash != std::string::npos && shard != "all" && shard != "partial")
      expected = static_cast<std::int64_t>(shard_pairs(plan.pair_count(), std::stoi(shard.substr(slash + 1)), std::stoi(shard)).size()) *
                 plan.jobs_per_pair();
  }
  std::string writers;
  for (const RunnerInfo& r : live_runners(db)) writers += (writers.empty() ? "" : ", ") + r.text();
  if (writers.empty() && (expected < 0 || static_cast<std::int64_t>(rows) >= expected)) return "";
  std::string note = "partial: " + std::to_string(rows) + (expected >= 0 ? " of " + std::to_string(expected) : std::string()) + " registrations";
  return note + (writers.empty() ? "; no process is writing this database" : "; a run is writing this database: " + writers);
}

Loaded load(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such results database (make one with `robicp study run --db " + path + "`)");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, not a results database");
  const ResultsDb db(path, ResultsDb::Mode::ReadOnly);
  Loaded out;
  out.rows = db.rows();
  if (out.rows.empty()) throw Error(path + ": the results database holds no registration (is `robicp study run` still at its start?)");
  out.partial = partial_note(db, out.rows.size());
  return out;
}

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// What the data lacks compared with the paper's study (skipped in the figures and the table).
std::vector<std::string> notes_of(const std::vector<Row>& rows, const Table3& t) {
  std::vector<std::string> notes, missing_f, missing_e;
  const auto present = filters_of(rows);
  for (const auto& f : paper_filter_names())
    if (std::find(present.begin(), present.end(), f) == present.end()) missing_f.push_back(f);
  for (const char* e : {"structured", "semi-structured", "unstructured"})
    if (std::find(t.environments.begin(), t.environments.end(), e) == t.environments.end()) missing_e.push_back(e);
  if (!missing_f.empty()) notes.push_back("Filters absent from the database, skipped: " + join(missing_f) + ".");
  if (!missing_e.empty())
    notes.push_back("Environments absent from the database, skipped: " + join(missing_e) +
                    "; the robustness verdict uses the " + std::to_string(t.environments.size()) + " present.");
  if (std::isnan(t.l1_all_dt)) notes.push_back("No L1 registration: no flat valley, so no parameter in bold and no filter robust.");
  if (std::isnan(t.l2_all_dt)) notes.push_back("No L2 registration: Fig. 2 has no L2 line.");
  for (const FilterResult& f : t.filters)
    for (const auto& env : t.environments)
      if (!f.cells.at(env).present) notes.push_back(f.filter + " has no registration in " + env + ": skipped there.");
  std::size_t failed = 0;
  for (const Row& r : rows) failed += r.status == "failed" || !std::isfinite(r.dt);
  if (failed) notes.push_back(std::to_string(failed) + " registrations failed; their errors count as they are (non-finite as infinite).");
  return notes;
}

// The datasets, pairs and perturbations behind each environment, for the report's first lines.
std::string data_summary(const std::vector<Row>& rows, const Table3& t) {
  std::map<std::string, std::set<std::string>> datasets;
  std::map<std::string, std::set<int>> pairs;
  std::set<int> perturbations;
  for (const Row& r : rows) {
    datasets[r.environment].insert(r.dataset);
    pairs[r.environment].insert(r.pair);
    perturbations.insert(r.perturbation);
  }
  std::ostringstream s;
  s << "| Environment | Datasets | Pairs | Registrations |\n|:---|:---|---:|---:|\n";
  for (const auto& env : t.environments) {
    std::size_t n = 0;
    for (const Row& r : rows) n += r.environment == env;
    s << "| " << env << " | " << join({datasets[env].begin(), datasets[env].end()}) << " | " << pairs[env].size()
      << " | " << n << " |\n";
  }
  s << "\n" << t.filters.size() << " filters, up to " << perturbations.size() << " perturbations per pair and configuration.\n";
  return s.str();
}

// Fig. 1's (filter, parameter): the 14 of the paper at Table III's "All". Fig. 1 illustrates Table I, so it
// does not follow the data: a study's best parameters are in metres of real scans, not of the toy.
std::vector<std::pair<std::string, double>> toy_filters() {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& name : paper_filter_names()) out.emplace_back(name, paper_parameter(name));
  return out;
}

// The final registration of Fig. 1: Cauchy MAD, robust in the paper and its choice for the mapping test.
constexpr const char* kFinalFilter = "Cauchy MAD";

struct Figures {
  std::string fig2, fig3, fig1;  // file names, "" when not drawn
};

Figures plot_figures(const Table3& t, const std::vector<Distribution>& dist, const ReportOptions& o,
                     const Gnuplot& g, std::ostream& log) {
  Figures f;
  f.fig2 = plot_fig2(t, o.out, g);
  log << "report: Fig. 2 " << (f.fig2.empty() ? "skipped (no parametrized filter)" : "written") << "\n";
  f.fig3 = plot_fig3(t, dist, o.out, g);
  log << "report: Fig. 3 written\n";
  Toy toy = make_toy(o.toy_seed);
  const std::pair<std::string, double> final_filter{kFinalFilter, paper_parameter(kFinalFilter)};
  register_toy(toy, final_filter.first, final_filter.second);
  f.fig1 = plot_fig1(toy, final_filter, toy_filters(), o.out, g);
  log << "report: Fig. 1 written\n";
  return f;
}

// Table III and the flat valleys, in Markdown.
std::string table3_section(const Table3& t) {
  std::ostringstream md;
  md << "\n## Table III: best parameters and their median translation errors\n\n" << table3_markdown(t)
     << "\nThe parameter of smallest median translation error in each environment, and over all environments "
        "(All). Median errors: the best filter of each column in **bold** (all of them on a tie at the printed "
        "precision). Parameters: in **bold** if inside the filter's global flat valley (the parameters whose all-environment median error is below L1's, "
     << format_mm(t.l1_all_dt) << " mm); All in **bold** if every environment's best parameter is in the valley, "
        "the paper's robustness rule (column Robust).\n\nFlat valleys:\n\n";
  for (const FilterResult& f : t.filters)
    if (f.parametrized)
      md << "- " << f.filter << ": "
         << (f.valley.empty ? std::string("none (never below L1)")
                            : "[" + format_parameter(f.valley.lo) + ", " + format_parameter(f.valley.hi) + "]")
         << (f.robust ? ", robust" : "") << "\n";
  return md.str();
}

// Figs. 2, 3 and 1 with their captions, in Markdown.
std::string figure_sections(const Figures& f, std::uint64_t toy_seed) {
  std::ostringstream md;
  if (!f.fig2.empty())
    md << "\n## Fig. 2: influence of the parameter\n\n![Fig. 2](" << f.fig2 << ")\n\n"
       << "Median translation error over all environments and overlaps against each filter's parameter; L1 and L2 "
          "dashed; the flat valley (below L1) shaded; each environment's best parameter marked on the curve.\n";
  if (!f.fig3.empty())
    md << "\n## Fig. 3: distribution of errors at the best parameters\n\n![Fig. 3](" << f.fig3 << ")\n\n"
       << "For each environment, every filter at its best parameter in that environment (in parentheses): box from "
          "the first to the third quartile, median line, whiskers at the 5th and 95th percentiles; log axes.\n";
  md << "\n## Fig. 1: a 2D toy and the weight fields\n\n![Fig. 1](" << f.fig1 << ")\n\n"
     << "Two overlapping noisy curves (seed " << toy_seed << "): the initial nearest-neighbour matches, the "
        "registration with " << kFinalFilter << ", then the weight w(e) a reading point would get at each "
        "position around the reference (Table I), normalised per panel (clamped at its 99th percentile, so L1's "
        "infinite weight on the curve saturates). Scales from the toy's initial errors: MAD for the MAD filters, "
        "1.9 median for Cauchy Berg (first iteration), 1 m otherwise. Parameters: the paper's Table III (All), "
        "as the toy illustrates Table I rather than this data.\n";
  return md.str();
}
}  // namespace

ReportSummary write_report(const ReportOptions& o, std::ostream& log) {
  const Loaded loaded = load(o.database);
  const std::vector<Row>& rows = loaded.rows;
  log << "report: " << rows.size() << " registrations in " << o.database << "\n";
  if (!loaded.partial.empty()) log << "report: " << loaded.partial << "\n";
  const Gnuplot g(o.gnuplot);
  g.check_available();
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) throw Error(o.out + ": cannot create the report folder: " + ec.message());

  ReportSummary sum;
  sum.rows = rows.size();
  const Table3 t = table3(rows);
  const std::vector<Distribution> dist = distributions(rows, t);
  sum.notes = notes_of(rows, t);
  if (!loaded.partial.empty()) sum.notes.insert(sum.notes.begin(), loaded.partial);
  const auto out = [&](const std::string& name, const std::string& text) {
    write_text((fs::path(o.out) / name).string(), text);
    sum.files.push_back(name);
  };
  out("table3.csv", table3_csv(t));
  out("fig2_medians.csv", fig2_csv(t));
  out("fig3_distributions.csv", fig3_csv(dist));
  log << "report: tables written\n";
  const Figures figs = plot_figures(t, dist, o, g, log);
  for (const auto& f : {figs.fig2, figs.fig3, figs.fig1})
    if (!f.empty()) sum.files.push_back(f);

  std::ostringstream md;
  md << "# Robust outlier filters for ICP: study report\n\n"
     << "From `" << o.database << "`: " << rows.size() << " registrations. Reproduces the Results section of "
        "Babin et al., \"Analysis of Robust Functions for Registration Algorithms\" (ICRA 2019).\n\n"
     << data_summary(rows, t);
  if (!sum.notes.empty()) {
    md << "\n## Partial data\n\n";
    for (const auto& n : sum.notes) md << "- " << n << "\n";
  }
  md << table3_section(t) << figure_sections(figs, o.toy_seed)
     << "\n## Data\n\n- [table3.csv](table3.csv): Table III, one line per filter and column\n"
        "- [fig2_medians.csv](fig2_medians.csv): every median curve (m, rad)\n"
        "- [fig3_distributions.csv](fig3_distributions.csv): Fig. 3's quantiles (mm, deg)\n"
        "- `*.dat`, `*.gp`: each figure's data and gnuplot script\n";
  out("report.md", md.str());
  log << "report: " << (fs::path(o.out) / "report.md").string() << "\n";
  return sum;
}

}  // namespace robicp::study::report
