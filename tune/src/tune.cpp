#include "robicp/tune/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>

#include "robicp/datasets/cloud_pair.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/study/runner.hpp"
#include "robicp/tune/consensus.hpp"
#include "robicp/tune/grid_refinement.hpp"
#include "robicp/tune/report.hpp"
#include "robicp/tune/state.hpp"
#include "robicp/util/transform_file.hpp"

namespace robicp::tune {

namespace fs = std::filesystem;
using study::FilterConfig;

namespace {
using Clock = std::chrono::steady_clock;

// What every stage shares: the options, the clock, the registrations left to run (max_jobs).
struct Context {
  const TuneOptions& o;
  std::ostream& log;
  State state;
  Clock::time_point start = Clock::now();
  std::int64_t jobs_left;
  int threads;
  std::vector<std::string> sources;  // pair:REF,READ rewritten with their consensus transform
  TuneResult result;

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  // Seconds left for registrations: the budget minus a margin for the report.
  double time_left() const { return o.budget.seconds * 0.99 - 0.5 - elapsed(); }
  std::string path(const std::string& name) const { return (fs::path(o.out) / name).string(); }
  bool stopped() const { return !result.complete; }
};

bool is_pair(const std::string& s) { return s.rfind("pair:", 0) == 0; }

// The stages whose rows are ranked (and counted by a count budget).
const std::vector<std::string> kRowStages = {"coarse", "refine", "refine-2", "refine-3", "refine-4"};

// The consensus reference of a pair without a transform, computed once and kept in OUT.
std::string with_consensus(Context& c, const std::string& source, std::size_t k) {
  const study::CloudPair files = study::parse_cloud_pair(source.substr(5));
  ReferenceNote note{source};
  if (!files.transform.empty()) {
    c.result.references.push_back(note);
    return source;
  }
  const std::string file = c.path("consensus-" + std::to_string(k) + ".txt"), key = "consensus." + std::to_string(k);
  if (!c.state.has(key) || !fs::exists(file)) {
    c.log << "consensus reference of " << source << " ...\n";
    ConsensusOptions co;
    co.max_translation = c.o.max_translation, co.max_angle_deg = c.o.max_angle_deg;
    co.config = c.o.config, co.seed = c.o.seed, co.threads = c.o.threads;
    const Eigen::Isometry3d initial = c.o.initial.empty() ? Eigen::Isometry3d::Identity() : read_transform(c.o.initial);
    const Consensus r = consensus_transform(read_cloud(files.reference), read_cloud(files.reading), initial, co);
    write_transform(file, r.transform);
    c.state.set(key, std::to_string(r.agreeing) + " " + std::to_string(r.total));
  }
  note.consensus = true;
  std::sscanf(c.state.get(key).c_str(), "%d %d", &note.agreeing, &note.total);
  c.result.references.push_back(note);
  return "pair:" + files.reference + "," + files.reading + "," + file;
}

// The plan of a stage over the tune's sources.
study::PlanOptions plan_options(const Context& c, std::vector<FilterConfig> configs, int pairs, int perturbations) {
  study::PlanOptions p;
  p.sources = c.sources;
  p.pairs = pairs;
  p.perturbations = perturbations;
  p.min_overlap = c.o.min_overlap, p.max_overlap = c.o.max_overlap;
  p.max_translation = c.o.max_translation, p.max_angle_deg = c.o.max_angle_deg;
  p.configs = std::move(configs);
  p.config = c.o.config;
  p.small_scans = c.o.small_scans;
  p.sim_scans = c.o.sim_scans;
  p.seed = c.o.seed;
  return p;
}

std::string reference_meta(const Context& c) {
  std::string s;
  for (const ReferenceNote& n : c.result.references) s += n.source + ": " + n.text() + "\n";
  return s;
}

std::vector<study::Row> rows_of(const Context& c, const std::vector<std::string>& names);

// Rows stored in the coarse and refined stages.
std::int64_t stored(const Context& c) {
  std::int64_t n = 0;
  for (const std::string& name : kRowStages)
    if (fs::exists(c.path(name + ".db"))) n += study::ResultsDb(c.path(name + ".db"), study::ResultsDb::Mode::ReadOnly).count();
  return n;
}

// Runs one stage into OUT/<name>.db within the time and job limits; false if it was stopped.
bool run_stage(Context& c, const std::string& name, const study::PlanOptions& p) {
  if (c.jobs_left == 0 || (c.o.budget.is_time && c.time_left() <= 0)) return c.result.complete = false;
  const study::Plan plan(p);
  study::RunOptions r;
  r.database = c.path(name + ".db");
  r.threads = c.threads;
  r.progress = c.o.progress;
  r.max_jobs = c.jobs_left;
  if (!c.o.budget.is_time) {  // a count budget bounds the rows of every stage together
    const std::int64_t left = c.o.budget.registrations - stored(c);
    r.max_jobs = r.max_jobs < 0 ? left : std::min(r.max_jobs, left);
  }
  r.label = "tune " + name;
  if (c.o.budget.is_time) r.time_limit = c.time_left();
  c.log << name << ": " << plan.pair_count() << " pairs x " << plan.configs().size() << " configurations x "
        << p.perturbations << " starts = " << plan.size() << " registrations\n";
  const study::RunSummary s = study::run_study(plan, r);
  study::ResultsDb(r.database).set_meta("reference", reference_meta(c));
  c.result.ran += s.ran;
  if (c.jobs_left > 0) c.jobs_left = std::max<std::int64_t>(0, c.jobs_left - s.ran);
  c.result.timed_out |= s.timed_out;
  if (s.interrupted || s.timed_out || s.already + s.ran + s.others < s.total) c.result.complete = false;
  return c.result.complete;
}

std::vector<FilterConfig> only_asked(const Context& c, std::vector<FilterConfig> configs) {
  if (c.o.filters.empty()) return configs;
  std::vector<FilterConfig> out;
  for (const FilterConfig& x : configs)
    if (x.filter == "L1" || std::find(c.o.filters.begin(), c.o.filters.end(), x.filter) != c.o.filters.end())
      out.push_back(x);
  return out;
}

std::vector<study::Row> rows_of(const Context& c, const std::vector<std::string>& names) {
  std::vector<study::Row> all;
  for (const auto& n : names) {
    if (!fs::exists(c.path(n + ".db"))) continue;
    const std::vector<study::Row> rows = study::ResultsDb(c.path(n + ".db"), study::ResultsDb::Mode::ReadOnly).rows();
    all.insert(all.end(), rows.begin(), rows.end());
  }
  return all;
}

// The wall time per registration and the fixed cost of a stage, measured on a small stage (time budgets).
Cost calibrate(Context& c) {
  if (!c.state.has("cost")) {
    // 14 configurations evenly picked along the coarse grid: its mix of fast and slow ones.
    const std::vector<FilterConfig> grid = only_asked(c, coarse_grid());
    std::vector<FilterConfig> once;
    for (std::size_t i = 0, n = std::min<std::size_t>(14, grid.size()); i < n; ++i) once.push_back(grid[i * grid.size() / n]);
    const double t0 = c.elapsed();
    if (!run_stage(c, "calibrate", plan_options(c, once, 1, 2))) return {};
    const double wall = c.elapsed() - t0;
    const std::vector<study::Row> rows = rows_of(c, {"calibrate"});
    double sum = 0;
    for (const auto& r : rows) sum += r.seconds;
    const double per = rows.empty() ? 0 : sum / rows.size() / c.threads;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g %.6g", std::max(0.0, wall - per * rows.size()), per);
    c.state.set("cost", buf);
  }
  Cost cost;
  std::sscanf(c.state.get("cost").c_str(), "%lf %lf", &cost.overhead_seconds, &cost.seconds_per_registration);
  return cost;
}

int total_pairs(const Context& c, int pairs) {
  int n = 0;
  for (const auto& s : c.sources) n += is_pair(s) ? 1 : pairs;
  return n;
}

// The most pairs, up to `pairs`, that every sequence source offers in the overlap range (halving until they do).
int offered_pairs(const Context& c, int pairs) {
  for (; pairs > 1; pairs /= 2) {
    try {
      study::Plan(plan_options(c, {{"L1", std::nan("")}}, pairs, 1)).resolve_pairs();
      return pairs;
    } catch (const Error& e) {
      c.log << "fewer than " << pairs << " pairs: " << e.what() << "\n";
    }
  }
  return 1;
}

// The coarse stage's pairs per sequence and starts: half of what is left of the budget.
study::PlanOptions coarse_plan(Context& c, const Cost& cost, const std::vector<FilterConfig>& configs) {
  if (!c.state.has("pairs")) {
    const int pairs_sources = static_cast<int>(std::count_if(c.sources.begin(), c.sources.end(), is_pair));
    const int seq = static_cast<int>(c.sources.size()) - pairs_sources;
    const std::int64_t n = c.o.budget.is_time ? cost.registrations_in(c.time_left() / 2) : c.o.budget.registrations / 2;
    StageSize s = size_stage(n, static_cast<int>(configs.size()), seq, pairs_sources);
    if (const int offered = offered_pairs(c, s.pairs); offered < s.pairs)
      s = {offered, perturbations_for(n, static_cast<int>(configs.size()), total_pairs(c, offered))};
    c.state.set("coarse_perturbations", std::to_string(s.perturbations));
    c.state.set("pairs", std::to_string(s.pairs));
  }
  return plan_options(c, configs, std::stoi(c.state.get("pairs")), std::stoi(c.state.get("coarse_perturbations")));
}

// How much longer a registration of `grid` takes than the mean coarse one: each configuration costs what the
// coarse sample of its filter nearest in parameter cost (configurations in a valley converge sooner).
double relative_cost(const std::vector<study::Row>& coarse, const std::vector<FilterConfig>& grid) {
  double all = 0, refined = 0;
  for (const auto& r : coarse) all += r.seconds;
  for (const FilterConfig& g : grid) {
    double nearest = std::numeric_limits<double>::infinity(), sum = 0;
    int n = 0;
    for (const auto& r : coarse) {
      if (r.filter != g.filter) continue;
      const double d = std::abs(std::log(r.parameter / g.parameter));
      if (d < nearest - 1e-9) nearest = d, sum = 0, n = 0;
      if (d <= nearest + 1e-9) sum += r.seconds, ++n;
    }
    refined += n ? sum / n : all / coarse.size();
  }
  return all > 0 && !grid.empty() ? (refined / grid.size()) / (all / coarse.size()) : 1.0;
}

// The refined stage: its grid from the coarse rows, its starts from the rest of the budget, both kept.
study::PlanOptions refine_plan(Context& c, Cost cost, double coarse_seconds, std::int64_t coarse_ran,
                               const study::PlanOptions& coarse) {
  if (!c.state.has("refine_configs")) {
    const std::vector<study::Row> rows = rows_of(c, {"coarse"});
    const std::vector<FilterConfig> grid = refine_grid(rows);
    if (grid.empty()) return {};
    if (coarse_ran > 0) cost.seconds_per_registration = std::max(0.0, coarse_seconds - cost.overhead_seconds) / coarse_ran;
    cost.seconds_per_registration *= relative_cost(rows, grid);
    const std::int64_t coarse_jobs = study::Plan(coarse).size();
    const std::int64_t unit = static_cast<std::int64_t>(grid.size()) * total_pairs(c, coarse.pairs);  // one start more
    // A time budget rounds to the nearest start count (the hard stop cuts the excess), a count rounds down.
    const std::int64_t n = c.o.budget.is_time ? cost.registrations_in(c.time_left()) + unit / 2
                                              : c.o.budget.registrations - coarse_jobs;
    const int perts = perturbations_for(n, static_cast<int>(grid.size()), total_pairs(c, coarse.pairs));
    c.state.set("refine_perturbations", std::to_string(perts));
    c.state.set("refine_configs", configs_text(grid));
  }
  return plan_options(c, parse_configs(c.state.get("refine_configs")), coarse.pairs,
                      std::stoi(c.state.get("refine_perturbations")));
}

// Stages of more starts for the refined grid while the budget has room for them (the calibrated sizes are
// estimates; these use the refined stage's own measured speed): refine-2, refine-3, refine-4.
void add_starts(Context& c, study::PlanOptions p, double seconds, std::int64_t ran) {
  const std::int64_t unit = static_cast<std::int64_t>(p.configs.size()) * total_pairs(c, p.pairs);
  for (int k = 2; k <= 4 && !c.stopped(); ++k) {
    const std::string name = "refine-" + std::to_string(k), key = name + "_perturbations";
    p.first_perturbation += p.perturbations;
    if (!c.state.has(key)) {
      if (c.o.budget.is_time && ran <= 0) return;  // no speed measured (a resumed run past the refined stage)
      const Cost cost{0, seconds / ran};
      const std::int64_t n = c.o.budget.is_time ? cost.registrations_in(c.time_left()) + unit / 2
                                                : c.o.budget.registrations - stored(c);
      if (c.o.budget.is_time ? c.time_left() < 0.03 * c.o.budget.seconds : n < unit) return;
      c.state.set(key, std::to_string(perturbations_for(n, static_cast<int>(p.configs.size()), total_pairs(c, p.pairs))));
    }
    p.perturbations = std::stoi(c.state.get(key));
    const double t0 = c.elapsed();
    const std::int64_t ran0 = c.result.ran;
    run_stage(c, name, p);
    seconds = c.elapsed() - t0, ran = c.result.ran - ran0;
  }
}

// OUT holds this tune (or nothing yet): the same sources and budget.
void adopt(Context& c) {
  std::string sources;
  for (const auto& s : c.o.sources) sources += (sources.empty() ? "" : " ") + s;
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"sources", sources}, {"budget", c.o.budget.text()}}) {
    if (!c.state.has(key)) c.state.set(key, value);
    else if (c.state.get(key) != value)
      throw Error(c.o.out + " holds a tune of another " + key + " (" + c.state.get(key) + "); give another --out");
  }
}
}  // namespace

std::string ReferenceNote::text() const {
  if (!consensus) return "ground truth";
  char buf[96];
  std::snprintf(buf, sizeof buf, "consensus: %d of %d runs agree (%.0f %%)", agreeing, total,
                total ? 100.0 * agreeing / total : 0.0);
  return buf;
}

TuneResult run_tune(const TuneOptions& o, std::ostream& log) {
  if (o.sources.empty()) throw Error("tune needs at least one source");
  fs::create_directories(o.out);
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Context c{o, log, State((fs::path(o.out) / "tune-state.txt").string()), Clock::now(), o.max_jobs, threads, {}, {}};
  c.result.complete = true;
  adopt(c);
  for (std::size_t k = 0; k < o.sources.size(); ++k) {
    if (is_pair(o.sources[k])) c.sources.push_back(with_consensus(c, o.sources[k], k));
    else c.sources.push_back(o.sources[k]), c.result.references.push_back({o.sources[k]});
  }
  const Cost cost = o.budget.is_time ? calibrate(c) : Cost{};
  if (!c.stopped()) {
    const study::PlanOptions coarse = coarse_plan(c, cost, only_asked(c, coarse_grid()));
    const double t0 = c.elapsed();
    const std::int64_t ran0 = c.result.ran;
    if (run_stage(c, "coarse", coarse)) {
      const study::PlanOptions refine = refine_plan(c, cost, c.elapsed() - t0, c.result.ran - ran0, coarse);
      const double t1 = c.elapsed();
      const std::int64_t ran1 = c.result.ran;
      if (!refine.configs.empty() && run_stage(c, "refine", refine)) add_starts(c, refine, c.elapsed() - t1, c.result.ran - ran1);
    }
  }
  const std::vector<study::Row> rows = rows_of(c, kRowStages);
  c.result.rows = static_cast<std::int64_t>(rows.size());
  c.result.seconds = c.elapsed();
  if (!rows.empty()) {
    c.result.ranking = rank_filters(rows);
    c.result.files = write_tune_outputs(o, c.result, rows, log);
  }
  return c.result;
}

}  // namespace robicp::tune
