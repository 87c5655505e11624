#include "robicp/study/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>

#include "robicp/study/report/table.hpp"

namespace robicp::study::report {

namespace {
constexpr double kDeg = 180.0 / 3.14159265358979323846;
// Log axes cannot show 0: errors below this (mm or deg) are drawn at it.
constexpr double kFloor = 1e-3;

std::string path_in(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

std::string env_colour(std::size_t i) {
  static const char* c[] = {"#1f77b4", "#9467bd", "#d62728", "#8c564b", "#e377c2", "#17becf"};
  return c[i % 6];
}

double floored(double v) { return std::isfinite(v) ? std::max(v, kFloor) : v; }

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// One dashed horizontal line at y (mm) over the whole panel, or nothing if y is not finite.
std::string hline(double y, const std::string& colour, const std::string& title) {
  if (!std::isfinite(y)) return "";
  return ", " + num(floored(y)) + " with lines dt 2 lw 2 lc rgb '" + colour + "' title " + quoted(title);
}
}  // namespace

bool log_sampled(const std::string& f) {
  for (const char* n : {"Huber MAD", "Cauchy", "Cauchy MAD", "Cauchy Berg", "SC MAD", "GM MAD", "Welsch MAD",
                        "Tukey MAD", "Student"})
    if (f == n) return true;
  return false;
}

std::string parameter_label(const std::string& f) {
  if (f == "Cauchy Berg") return "target scale σ* (m)";
  if (f == "Max. Dist.") return "max. distance (m)";
  if (f == "Trim") return "overlap ratio f";
  if (f == "Var. Trim.") return "λ";
  return log_sampled(f) ? "k" : "parameter";
}

namespace {
// Per panel, block 2i the all-environment curve, block 2i+1 the environments' best parameters.
std::string fig2_data(const Table3& t, const std::vector<const FilterResult*>& panels) {
  std::ostringstream dat;
  for (const FilterResult* f : panels) {
    dat << "# " << f->filter << ": parameter, median dt (mm), count, in the flat valley\n";
    for (const Sample& s : f->curves.at(kAll))
      if (!std::isnan(s.parameter))
        dat << num(s.parameter) << ' ' << num(floored(s.median_dt * 1000)) << ' ' << s.count << ' '
            << f->valley.contains(s.parameter) << '\n';
    dat << "\n\n# " << f->filter << ": best parameter of each environment, all-environment median there (mm), environment\n";
    for (std::size_t e = 0; e < t.environments.size(); ++e) {
      const Cell& c = f->cells.at(t.environments[e]);
      if (!c.present || std::isnan(c.best.parameter)) continue;
      for (const Sample& s : f->curves.at(kAll))
        if (s.parameter == c.best.parameter) dat << num(s.parameter) << ' ' << num(floored(s.median_dt * 1000)) << ' ' << e << '\n';
    }
    dat << "\n\n";
  }
  return dat.str();
}

// One y range (mm) for every panel, so filters compare at a glance (the paper's Fig. 2 shares its axis).
std::pair<double, double> fig2_yrange(const Table3& t, const std::vector<const FilterResult*>& panels) {
  double ylo = std::numeric_limits<double>::infinity(), yhi = 0;
  const auto extend = [&](double m) {
    if (std::isfinite(m)) ylo = std::min(ylo, floored(m * 1000)), yhi = std::max(yhi, floored(m * 1000));
  };
  extend(t.l1_all_dt);
  extend(t.l2_all_dt);
  for (const FilterResult* f : panels)
    for (const Sample& s : f->curves.at(kAll)) extend(s.median_dt);
  if (!(yhi > 0)) ylo = 1, yhi = 10;
  ylo /= 1.5;
  yhi *= 1.5;
  return {ylo, yhi};
}

// Panel i of a cols x rows grid, each h x w of the canvas, above the legend's strip.
void fig2_panel(std::ostringstream& gp, const Table3& t, const FilterResult& f, std::size_t i, int cols, int rows,
                double w, double h, double legend) {
  const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
  gp << "set origin " << num(c * w) << ',' << num(legend + (rows - 1 - r) * h) << "\nset size " << num(w) << ','
     << num(h) << "\nset title " << quoted(f.filter) << "\nset xlabel " << quoted(parameter_label(f.filter)) << '\n'
     << (log_sampled(f.filter) ? "set logscale x\nset format x '10^{%L}'\n" : "unset logscale x\nset format x '%g'\n")
     << "unset object 1\n";
  if (!f.valley.empty)
    gp << "set object 1 rect from " << num(f.valley.lo) << ", graph 0 to " << num(f.valley.hi)
       << ", graph 1 behind fc rgb '#d8eed8' fs solid 1.0 noborder\n";
  gp << "plot 'fig2_parameters.dat' index " << 2 * i << " using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black', '' index " << 2 * i
     << " using 1:($4 > 0 ? $2 : NaN) with points pt 7 ps 1.2 lc rgb '#2ca25f'"
     << hline(t.l1_all_dt * 1000, "#ff7f0e", "") << hline(t.l2_all_dt * 1000, "#7f7f7f", "");
  // Nested sizes, so environments with the same best parameter stay visible.
  for (std::size_t e = 0; e < t.environments.size(); ++e)
    gp << ", '' index " << 2 * i + 1 << " using 1:($3 == " << e << " ? $2 : NaN) with points pt " << 4 + 2 * e
       << " ps " << 1.8 + 0.6 * e << " lw 2 lc rgb '" << env_colour(e) << "'";
  gp << '\n';
}

// The shared legend: an empty plot whose only content is the key.
void fig2_legend(std::ostringstream& gp, const Table3& t, double legend) {
  gp << "set origin 0,0\nset size 1," << num(legend) << "\nunset title\nunset xlabel\nunset ylabel\nunset logscale\n"
     << "unset object 1\nunset border\nunset tics\nunset grid\nset xrange [0:1]\nset yrange [0:1]\n"
     << "set key on horizontal center center samplen 4 width 2 font 'Sans,10'\n"
     << "plot NaN with linespoints pt 7 lw 1.5 lc rgb 'black' title 'median, all environments'"
     << ", NaN with lines dt 2 lw 2 lc rgb '#ff7f0e' title 'L1'"
     << ", NaN with lines dt 2 lw 2 lc rgb '#7f7f7f' title 'L2'"
     << ", NaN with boxes fs solid 1.0 lc rgb '#d8eed8' title 'flat valley (below L1)'"
     << ", NaN with points pt 7 ps 1.2 lc rgb '#2ca25f' title 'in the valley'";
  for (std::size_t e = 0; e < t.environments.size(); ++e)
    gp << ", NaN with points pt " << 4 + 2 * e << " ps " << 1.8 + 0.6 * e << " lw 2 lc rgb '" << env_colour(e) << "' title "
       << quoted(t.environments[e] + " best");
  gp << "\nunset multiplot\n";
}
}  // namespace

// Fig. 2 (paper: "Influence of the parameter's value on the translation registration accuracy").
std::string plot_fig2(const Table3& t, const std::string& dir, const Gnuplot& g) {
  std::vector<const FilterResult*> panels;
  for (const auto& f : t.filters)
    if (f.parametrized) panels.push_back(&f);
  if (panels.empty()) return "";
  write_text(path_in(dir, "fig2_parameters.dat"), fig2_data(t, panels));
  const auto [ylo, yhi] = fig2_yrange(t, panels);

  const int cols = std::min<int>(4, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  // Pixels: a 320 px row per panel, 45 px for the title above, 70 px for the shared legend below.
  const int height = 320 * rows + 115;
  const double legend = 70.0 / height, top = 45.0 / height, h = (1.0 - legend - top) / rows, w = 1.0 / cols;
  std::ostringstream gp;
  gp << "set terminal " << g.png_terminal() << " size " << 380 * cols << ',' << height
     << " font 'Sans,9'\nset output 'fig2_parameters.png'\n"
     << "set multiplot title 'Fig. 2: median translation error vs parameter, all environments and overlaps' "
        "font 'Sans,11'\n"
     << "set logscale y\nset yrange [" << num(ylo) << ':' << num(yhi) << "]\nset grid xtics ytics mytics lc rgb '#dddddd'\n"
     << "set ylabel 'median |Δt| (mm)'\nset key off\n"
     << "set lmargin 9\nset rmargin 3\nset bmargin 3.5\nset tmargin 1.8\n";
  for (std::size_t i = 0; i < panels.size(); ++i) fig2_panel(gp, t, *panels[i], i, cols, rows, w, h, legend);
  fig2_legend(gp, t, legend);
  const std::string script = path_in(dir, "fig2_parameters.gp");
  write_text(script, gp.str());
  g.run(script);
  return "fig2_parameters.png";
}

// Fig. 3 (paper: "Histogram of the performance of each outlier filter for the parameter value with lowest
// median error in that particular environment"), as box plots.
std::string plot_fig3(const Table3& t, const std::vector<Distribution>& ds, const std::string& dir, const Gnuplot& g) {
  if (ds.empty()) return "";
  // Data: block e = environment e; x, q1, p05, p95, q3, median for dt (mm) then dtheta (deg), colour, label.
  std::ostringstream dat;
  for (const std::string& env : t.environments) {
    dat << "# " << env << ": x q1 p05 p95 q3 median (dt mm) q1 p05 p95 q3 median (dtheta deg) colour label\n";
    int x = 0;
    for (const FilterResult& f : t.filters) {
      ++x;
      for (const Distribution& d : ds) {
        if (d.environment != env || d.filter != f.filter) continue;
        dat << x;
        for (const auto& [s, u] : {std::pair{&d.dt, 1000.0}, std::pair{&d.dtheta, kDeg}})
          for (double v : {s->q1, s->p05, s->p95, s->q3, s->median}) dat << ' ' << num(floored(v * u));
        const int colour = f.filter == "L2" ? 0x7f7f7f : f.filter == "L1" ? 0xff7f0e : f.parametrized ? 0x4c8cc8 : 0x999999;
        dat << ' ' << colour << " \"" << f.filter << " (" << format_parameter(d.parameter) << ")\"\n";
      }
    }
    dat << "\n\n";
  }
  write_text(path_in(dir, "fig3_distributions.dat"), dat.str());

  const std::size_t n = t.environments.size(), nf = t.filters.size();
  std::ostringstream gp;
  gp << "set terminal " << g.png_terminal() << " size " << std::max<std::size_t>(420, 40 * nf + 140) * n << ",900 font 'Sans,9'\n"
     << "set output 'fig3_distributions.png'\n"
     << "set multiplot layout 2," << n << " title \"Fig. 3: errors at each filter's best parameter in each environment\\n"
        "{/*0.8 box: quartiles, line: median, whiskers: 5th-95th percentiles}\" font 'Sans,11'\n"
     << "set logscale y\nset format y '10^{%L}'\nset grid ytics mytics lc rgb '#dddddd'\nset key off\n"
     << "set style fill solid 0.5 border -1\nset boxwidth 0.6\nset xrange [0.3:" << nf + 0.7 << "]\n"
     << "set xtics rotate by 50 right font 'Sans,8' nomirror\nset bmargin 9\nset lmargin 9\n";
  for (int q = 0; q < 2; ++q) {
    // One range per row, so the environments compare at a glance (the paper: "WS is by far the hardest").
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (const Distribution& d : ds) {
      const Spread& s = q == 0 ? d.dt : d.dtheta;
      const double u = q == 0 ? 1000 : kDeg;
      for (double v : {s.p05, s.p95})
        if (std::isfinite(v)) lo = std::min(lo, floored(v * u)), hi = std::max(hi, floored(v * u));
    }
    if (hi > 0) gp << "set yrange [" << num(lo / 1.5) << ':' << num(hi * 1.5) << "]\n";
    else gp << "set autoscale y\n";
    for (std::size_t e = 0; e < n; ++e) {
      const int c = q == 0 ? 2 : 7;  // first column of the quantity's block
      gp << "set title " << quoted(t.environments[e] + (q == 0 ? ": translation" : ": rotation")) << '\n'
         << "set ylabel " << quoted(q == 0 ? "|Δt| (mm)" : "θ (deg)") << '\n'
         << "plot 'fig3_distributions.dat' index " << e << " using 1:" << c << ':' << c + 1 << ':' << c + 2 << ':' << c + 3
         << ":12:xtic(13) with candlesticks whiskerbars 0.5 lc rgb variable, '' index " << e << " using 1:" << c + 4
         << ':' << c + 4 << ':' << c + 4 << ':' << c + 4 << " with candlesticks lw 2 lc rgb 'black'\n";
    }
  }
  gp << "unset multiplot\n";
  const std::string script = path_in(dir, "fig3_distributions.gp");
  write_text(script, gp.str());
  g.run(script);
  return "fig3_distributions.png";
}

}  // namespace robicp::study::report
