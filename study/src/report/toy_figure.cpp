// Fig. 1 of the paper: the toy registration and the weight fields of the filters.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "robicp/study/report/aggregate.hpp"
#include "robicp/study/report/figures.hpp"
#include "robicp/study/report/table.hpp"

namespace robicp::study::report {

namespace {
constexpr int kNx = 150, kNy = 70;  // weight field grid

std::string points_block(const Eigen::Matrix2Xd& m) {
  std::ostringstream s;
  for (Eigen::Index i = 0; i < m.cols(); ++i) s << m(0, i) << ' ' << m(1, i) << '\n';
  return s.str() + "\n\n";
}

// Each field divided by its 99th percentile on the grid and clamped to 1: the shapes compare across
// filters, and L1's infinite weight on the curve saturates instead of flattening the rest to black.
void normalise(std::vector<double>& w) {
  double ref = quantile(w, 0.99);
  if (!(ref > 0)) ref = *std::max_element(w.begin(), w.end());
  if (!(ref > 0)) ref = 1;
  for (double& v : w) v = std::min(1.0, v / ref);
}

std::string title_of(const std::string& f, double p) {
  if (std::isnan(p)) return f;
  const std::string symbol = f == "Cauchy Berg" ? "σ*" : f == "Max. Dist." ? "d" : f == "Trim" ? "f" : f == "Var. Trim." ? "λ" : "k";
  return f + ", " + symbol + " = " + format_parameter(p);
}

// Block 0 reference, 1 initial reading, 2 initial matches (x y dx dy), 3 final reading.
std::string fig1_points(const Toy& toy) {
  std::ostringstream pts;
  pts << points_block(toy.reference) << points_block(toy.reading);
  for (Eigen::Index i = 0; i < toy.reading.cols(); ++i) {
    const Eigen::Vector2d a = toy.reading.col(i), b = toy.reference.col(toy.initial_match[i]);
    pts << a.x() << ' ' << a.y() << ' ' << b.x() - a.x() << ' ' << b.y() - a.y() << '\n';
  }
  pts << "\n\n" << points_block(toy.final_reading);
  return pts.str();
}

// The weight fields on a kNx x kNy grid over [lo, hi]: x y then one column of normalised weight per filter.
std::string fig1_fields(const Toy& toy, const std::vector<std::pair<std::string, double>>& filters,
                        const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  std::vector<double> dist;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i)
      dist.push_back(nearest(toy.reference, {lo.x() + (hi.x() - lo.x()) * i / (kNx - 1), lo.y() + (hi.y() - lo.y()) * j / (kNy - 1)}));
  std::vector<std::vector<double>> fields;
  for (const auto& [f, p] : filters) {
    const auto w = toy_weight(f, p, toy.initial_errors);
    std::vector<double> v;
    for (double d : dist) v.push_back(w(d));
    normalise(v);
    fields.push_back(std::move(v));
  }
  std::ostringstream field;
  for (int j = 0; j < kNy; ++j) {
    for (int i = 0; i < kNx; ++i) {
      field << lo.x() + (hi.x() - lo.x()) * i / (kNx - 1) << ' ' << lo.y() + (hi.y() - lo.y()) * j / (kNy - 1);
      for (const auto& v : fields) field << ' ' << v[j * kNx + i];
      field << '\n';
    }
    field << '\n';
  }
  return field.str();
}
}  // namespace

std::string plot_fig1(const Toy& toy, const std::pair<std::string, double>& final_filter,
                      const std::vector<std::pair<std::string, double>>& filters, const std::string& dir,
                      const Gnuplot& g) {
  namespace fs = std::filesystem;
  // The field's frame: the reference and the initial reading with a margin.
  Eigen::Matrix2Xd all(2, toy.reference.cols() + toy.reading.cols());
  all << toy.reference, toy.reading;
  const Eigen::Vector2d margin(0.5, 0.9);
  const Eigen::Vector2d lo = all.rowwise().minCoeff() - margin, hi = all.rowwise().maxCoeff() + margin;

  write_text((fs::path(dir) / "fig1_toy_points.dat").string(), fig1_points(toy));
  write_text((fs::path(dir) / "fig1_toy_fields.dat").string(), fig1_fields(toy, filters, lo, hi));

  const int panels = 2 + static_cast<int>(filters.size()), cols = 4, rows = (panels + cols - 1) / cols;
  const double aspect = (hi.y() - lo.y()) / (hi.x() - lo.x());
  std::ostringstream gp;
  gp << "set terminal " << g.png_terminal() << " size " << 400 * cols << ',' << static_cast<int>(rows * (340 * aspect + 80) + 60)
     << " font 'Sans,9'\nset output 'fig1_toy.png'\n"
     << "set multiplot layout " << rows << ',' << cols << " title 'Fig. 1: 2D toy registration (blue circles: reference, "
        "red squares: reading; m) and weight fields w(e) of a reading point (normalised per panel)' font 'Sans,11'\n"
     << "set size ratio -1\nset xrange [" << lo.x() << ':' << hi.x() << "]\nset yrange [" << lo.y() << ':' << hi.y() << "]\n"
     << "unset key\nunset colorbox\nset tics font 'Sans,7'\nset cbrange [0:1]\n"
     << "set palette defined (0 '#000004', 0.25 '#51127c', 0.5 '#b73779', 0.75 '#fc8961', 1 '#fcfdbf')\n"
     << "ref = \"'fig1_toy_points.dat' index 0 using 1:2 with points pt 6 ps 0.6 lc rgb '#1f77b4'\"\n"
     << "set title 'initial: nearest-neighbour matches'\n"
     << "plot 'fig1_toy_points.dat' index 2 using 1:2:3:4 with vectors nohead lc rgb '#999999', @ref, "
        "'' index 1 using 1:2 with points pt 4 ps 0.6 lc rgb '#d62728'\n"
     << "set title " << quoted("final: " + title_of(final_filter.first, final_filter.second)) << '\n'
     << "plot @ref, 'fig1_toy_points.dat' index 3 using 1:2 with points pt 4 ps 0.6 lc rgb '#d62728'\n";
  for (std::size_t k = 0; k < filters.size(); ++k)
    gp << "set title " << quoted(title_of(filters[k].first, filters[k].second)) << '\n'
       << "plot 'fig1_toy_fields.dat' using 1:2:" << 3 + k << " with image, "
       << "'fig1_toy_points.dat' index 0 using 1:2 with points pt 7 ps 0.3 lc rgb '#7fb8ff'\n";
  gp << "unset multiplot\n";
  const std::string script = (fs::path(dir) / "fig1_toy.gp").string();
  write_text(script, gp.str());
  g.run(script);
  return "fig1_toy.png";
}

}  // namespace robicp::study::report
