// Renders one simulated scan of each environment as a PNG (top view and side view, coloured by
// height) with gnuplot, and prints points and time per scan. For docs/environments.md:
//   render_environments [--out docs/img] [--seed 1] [--scan 14]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "robicp/datasets/sim/simulated_dataset.hpp"

namespace {

using robicp::Index;
using robicp::PointCloud;
using robicp::study::Environment;
using robicp::study::SimulatedDataset;

struct Args {
  std::string out = "docs/img";
  std::uint64_t seed = 1;
  int scan = 14;  // shows the hall from a corridor, the gazebo with the building corner, a slope in the forest
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--out") a.out = value;
    else if (key == "--seed") a.seed = std::stoull(value);
    else if (key == "--scan") a.scan = std::stoi(value);
    else throw std::runtime_error("unknown option " + key);
  }
  return a;
}

// World-frame points (x y z), then a blank-separated block with the walk (x y z, 1 for this scan's
// pose) for gnuplot's `index`.
void write_data(const std::string& file, const SimulatedDataset& ds, int i, const PointCloud& world) {
  std::ofstream f(file);
  for (Index k = 0; k < world.size(); ++k)
    f << world.points(0, k) << ' ' << world.points(1, k) << ' ' << world.points(2, k) << '\n';
  f << "\n\n";
  for (int j = 0; j < ds.size(); ++j) {
    const Eigen::Vector3d p = ds.pose(j).translation();
    f << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << (j == i ? 1 : 0) << '\n';
  }
}

// Two top views (all points; only those below `cut`, a plan without ceiling or canopy) above a side
// view, height as colour; the walk's poses in black, this scan's in red.
std::string script(const std::string& data, const std::string& png, const std::string& title, double cut) {
  const std::string walk = "'' index 1 using 1:2 with points pt 6 ps 0.6 lc 'black', "
                           "'' index 1 using ($4 > 0 ? $1 : NaN):2 with points pt 3 ps 2.5 lw 2 lc 'red'";
  const std::string c = std::to_string(cut);
  return "set terminal pngcairo size 1400,1000 font 'Sans,10'\n"
         "set output '" + png + "'\n"
         "set palette defined (0 '#30123b', 1 '#4686fb', 2 '#1be5b5', 3 '#a4fc3c', 4 '#fbb938', 5 '#e4460a', 6 '#7a0403')\n"
         "unset key\nset multiplot title '" + title + "'\n"
         "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset cblabel 'z (m)'\n"
         "set origin 0,0.3\nset size 0.5,0.66\nset title 'top view'\n"
         "plot '" + data + "' index 0 using 1:2:3 with dots palette, " + walk + "\n"
         "set origin 0.5,0.3\nset size 0.5,0.66\nset title 'top view, points below z = " + c.substr(0, c.find('.') + 2) + " m'\n"
         "plot '" + data + "' index 0 using 1:2:($3 < " + c + " ? $3 : NaN) with dots palette, " + walk + "\n"
         "set size noratio\nset origin 0,0\nset size 1,0.3\nset title 'side view'\nset ylabel 'z (m)'\n"
         "plot '" + data + "' index 0 using 1:3:3 with dots palette\n"
         "unset multiplot\n";
}

void render(Environment env, const Args& args) {
  const SimulatedDataset ds(env, args.seed);
  const auto t0 = std::chrono::steady_clock::now();
  PointCloud cloud = ds.scan(args.scan);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-20s %3d primitives  scan %d: %6ld points in %.3f s\n", ds.name().c_str(), ds.scene().size(),
              args.scan, static_cast<long>(cloud.size()), seconds);
  cloud.transform(ds.pose(args.scan));
  const auto tmp = std::filesystem::temp_directory_path();
  const std::string data = (tmp / (ds.name() + ".dat")).string(), gp = (tmp / (ds.name() + ".gp")).string();
  write_data(data, ds, args.scan, cloud);
  const std::string png = args.out + "/env_" + robicp::study::to_string(env) + ".png";
  const std::string title = ds.name() + ", seed " + std::to_string(args.seed) + ", scan " +
                            std::to_string(args.scan) + " (" + std::to_string(cloud.size()) + " points)";
  std::ofstream(gp) << script(data, png, title, ds.pose(args.scan).translation().z() + 3.0);
  if (std::system(("gnuplot " + gp).c_str()) != 0) throw std::runtime_error("gnuplot failed on " + gp);
  std::filesystem::remove(data);
  std::filesystem::remove(gp);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = parse(argc, argv);
    std::filesystem::create_directories(args.out);
    for (Environment env : {Environment::Structured, Environment::SemiStructured, Environment::Unstructured})
      render(env, args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_environments: %s\n", e.what());
    return 1;
  }
  return 0;
}
