#include "robicp/tune/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "robicp/study/report/aggregate.hpp"
#include "robicp/study/report/figures.hpp"
#include "robicp/support/gnuplot.hpp"
#include "robicp/tune/config_writer.hpp"

namespace robicp::tune {

namespace {
std::string pick_comment(const char* what, const Pick& p, const TuneOptions& o) {
  char parameter[40] = "", buf[512];
  if (!std::isnan(p.parameter)) std::snprintf(parameter, sizeof parameter, " at %.6g", p.parameter);
  std::snprintf(buf, sizeof buf, "robicp tune, %s: %s%s (median translation error %.1f mm)\nbase: %s", what,
                p.filter.c_str(), parameter, 1000 * p.median_dt, o.config.empty() ? "the paper's Table II" : o.config.c_str());
  return buf;
}

// best.yaml and robust.yaml.
std::vector<std::string> write_configs(const TuneOptions& o, const Ranking& r) {
  const std::string base = base_config_text(o.config);
  const std::pair<const char*, const Pick*> picks[] = {{"best", &r.best}, {"robust", &r.robust}};
  std::vector<std::string> files;
  for (const auto& [name, pick] : picks) {
    const std::string file = std::string(name) + ".yaml";
    write_config((std::filesystem::path(o.out) / file).string(), config_with_filter(base, pick->filter, pick->parameter),
                 pick_comment(name == std::string("best") ? "lowest median error" : "widest flat valley within 20 % of the best median",
                              *pick, o));
    files.push_back(file);
  }
  return files;
}

std::string markdown(const TuneOptions& o, const TuneResult& res, std::size_t rows, const std::string& fig) {
  std::ostringstream s;
  s << "# robicp tune\n\n" << rows << " registrations (" << res.ran << " run now, budget " << o.budget.text() << ", "
    << res.seconds << " s)" << (res.complete ? "" : res.timed_out ? "; the time budget cut the last stage" : "; not finished: run the same command again to go on")
    << ".\n\n## Sources and references\n\n";
  for (const ReferenceNote& n : res.references) s << "- `" << n.source << "`: " << n.text() << "\n";
  s << "\nA registration fails beyond " << kFailureMeters << " m or " << kFailureDegrees
    << " deg. Valley widths: decades for log-sampled parameters, parameter units otherwise.\n\n## Ranking\n\n"
    << ranking_markdown(res.ranking) << "\nConfigs: [best.yaml](best.yaml), [robust.yaml](robust.yaml) "
    << "(`robicp register --config`, `robicp map --config`, `Pipeline.from_yaml`).\n";
  if (!fig.empty()) s << "\n## Valleys\n\nMedian translation error against each filter's parameter, all pairs; the flat valley shaded.\n\n![valleys](" << fig << ")\n";
  s << "\nThe stage databases (coarse.db, refine*.db) are study results: `robicp report " << o.out << "/coarse.db --out DIR`.\n";
  return s.str();
}
}  // namespace

std::vector<std::string> write_tune_outputs(const TuneOptions& o, const TuneResult& res, const std::vector<study::Row>& rows,
                                            std::ostream& log) {
  std::vector<std::string> files = write_configs(o, res.ranking);
  std::string fig;
  try {
    const Gnuplot g(o.gnuplot);
    g.check_available();
    fig = study::report::plot_fig2(study::report::table3(rows), o.out, g);
    if (!fig.empty()) files.push_back(fig);
  } catch (const Error& e) {
    log << "no valley plots: " << e.what() << "\n";
  }
  write_text((std::filesystem::path(o.out) / "report.md").string(), markdown(o, res, rows.size(), fig));
  files.push_back("report.md");
  return files;
}

}  // namespace robicp::tune
