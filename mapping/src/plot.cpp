#include "robicp/mapping/plot.hpp"

#include <filesystem>
#include <sstream>

#include "robicp/support/gnuplot.hpp"

namespace robicp::mapping {

namespace {
// One gnuplot data block per run: x y of every pose.
void block(std::ostringstream& out, const Run& r) {
  out << "# " << r.label << "\n";
  for (const auto& T : r.poses) out << T.translation().x() << " " << T.translation().y() << "\n";
  out << "\n\n";
}
}  // namespace

void plot_trajectories(const std::string& png, const std::vector<Run>& runs, const Run* reference,
                       const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path out(png);
  const std::string stem = (out.parent_path() / out.stem()).string();
  std::ostringstream data, script;
  data.precision(10);
  std::vector<const Run*> all;
  if (reference) all.push_back(reference);
  for (const Run& r : runs) all.push_back(&r);
  for (const Run* r : all) block(data, *r);
  write_text(stem + ".dat", data.str());

  const Gnuplot gp;
  gp.check_available();
  script << "set terminal " << gp.png_terminal() << " size 1200,800 font ',10'\n"
         << "set output " << quoted(out.filename().string()) << "\n"
         << "set title " << quoted(title) << "\nset size ratio -1\nset grid\nset key outside right\n"
         << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nplot ";
  const std::string dat = quoted(fs::path(stem + ".dat").filename().string());
  for (size_t i = 0; i < all.size(); ++i) {
    const bool ref = reference && i == 0;
    static const char* const colours[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a65628", "#f781bf", "#999999", "#66c2a5", "#e6ab02"};
    const std::string style = ref ? "lc rgb 'black' lw 2" : std::string("lc rgb '") + colours[(i - (reference ? 1 : 0)) % 10] + "' lw 1.2";
    script << (i ? ", \\\n  " : "") << dat << " index " << i << " with lines " << style << " title " << quoted(all[i]->label)
           << ", " << dat << " index " << i << " every ::" << (all[i]->poses.empty() ? 0 : all[i]->poses.size() - 1)
           << " with points pt 6 ps 2 " << style << " notitle";
  }
  script << "\n";
  write_text(stem + ".gp", script.str());
  gp.run(stem + ".gp");
}

}  // namespace robicp::mapping
