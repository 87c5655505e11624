// bench/peers: robicp, Open3D, PCL (and small_gicp where built) side by side on the same pairs, starts and
// clouds, on one thread or --threads N.
// For each pair: robicp's reference filters once (the peers get the filtered reference and compute their
// own normals, knn 20, as robicp's matched rows do on the same points); for each start: robicp's reading
// filters once (the peers get that filtered reading), then every method from the same perturbed start,
// interleaved so load changes affect all alike.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "peers.hpp"
#include "robicp/datasets/perturbation.hpp"
#include "robicp/util/random.hpp"
#include "table.hpp"

namespace {

const char* const kUsage =
    "peers: robicp, Open3D, PCL and small_gicp on the same pairs, starts and clouds (docs/peers.md)\n"
    "  --starts N          perturbed starts per pair (32)\n"
    "  --pairs K           pairs per pair type (2)\n"
    "  --seed S            seed of pairs, starts and sampling (1)\n"
    "  --out DIR           tables and registrations.csv (peers-out)\n"
    "  --data DIR          the shared data directory (../shared/data next to the source)\n"
    "  --max-corr M        the peers' and robicp matched's max correspondence distance, m (1.5)\n"
    "  --normals own|robicp  the peers estimate their reference normals (own) or take robicp matched's\n"
    "  --min-diff-trans M  robicp matched's and PCL's stopping translation step, m (0.001)\n"
    "  --min-diff-rot RAD  robicp matched's and PCL's stopping rotation step, rad (0.001)\n"
    "  --libraries LIST    which to run, comma-separated, robicp included (robicp,open3d,pcl[,small_gicp])\n"
    "  --threads N         threads of one registration: robicp, Open3D, small_gicp; PCL has one (1)\n"
    "  --matched-stop peers|steps|open3d  robicp matched stops as Open3D does where it runs Open3D's\n"
    "                      algorithm (L2, L1, Cauchy, Max. Dist.) and on the steps elsewhere (peers), on the steps\n"
    "                      everywhere, or as Open3D does everywhere\n";

std::set<std::string> all_libraries() {
#ifdef ROBICP_HAVE_SMALL_GICP
  return {"robicp", "open3d", "pcl", "small_gicp"};
#else
  return {"robicp", "open3d", "pcl"};
#endif
}

struct Options {
  int starts = 32, pairs = 2;
  std::string out = "peers-out", data = ROBICP_DATA_DIR;
  std::uint64_t seed = 1;
  double max_correspondence = 1.5;
  bool robicp_normals = false;  // the peers take robicp's reference normals instead of estimating their own
  double min_diff_translation = 1e-3, min_diff_rotation = 1e-3;  // robicp matched's and PCL's stopping steps
  std::set<std::string> libraries = all_libraries();
  int threads = 1;
  peers::PeerSettings::Stop matched_stop = peers::PeerSettings::Stop::Peers;
};

std::set<std::string> parse_libraries(const std::string& list) {
  std::set<std::string> out;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    if (!all_libraries().count(name))
      throw std::runtime_error("--libraries: '" + name + "' is not one of the libraries built in (see --help)");
    out.insert(name);
  }
  if (!out.count("robicp")) throw std::runtime_error("--libraries: robicp is the baseline of every comparison; list it");
  return out;
}

double positive(const std::string& option, const char* v) {
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end || !(x > 0)) throw std::runtime_error(option + ": expected a positive number, got '" + v + "'");
  return x;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (!v) throw std::runtime_error("missing value after " + a);
    if (a == "--starts") o.starts = std::atoi(v);
    else if (a == "--pairs") o.pairs = std::atoi(v);
    else if (a == "--out") o.out = v;
    else if (a == "--data") o.data = v;
    else if (a == "--seed") o.seed = std::strtoull(v, nullptr, 10);
    else if (a == "--max-corr") o.max_correspondence = std::atof(v);
    else if (a == "--min-diff-trans") o.min_diff_translation = positive(a, v);
    else if (a == "--min-diff-rot") o.min_diff_rotation = positive(a, v);
    else if (a == "--libraries") o.libraries = parse_libraries(v);
    else if (a == "--threads") o.threads = static_cast<int>(positive(a, v));
    else if (a == "--matched-stop") {
      const std::string stop = v;
      if (stop == "peers") o.matched_stop = peers::PeerSettings::Stop::Peers;
      else if (stop == "steps") o.matched_stop = peers::PeerSettings::Stop::Steps;
      else if (stop == "open3d") o.matched_stop = peers::PeerSettings::Stop::Open3d;
      else throw std::runtime_error("--matched-stop: peers, steps or open3d, not '" + stop + "'");
    }
    else if (a == "--normals") {
      if (std::string(v) != "own" && std::string(v) != "robicp") throw std::runtime_error("--normals: own or robicp");
      o.robicp_normals = std::string(v) == "robicp";
    }
    else throw std::runtime_error("unknown option " + a + " (see --help)");
    ++i;
  }
  return o;
}

// A table row: a library's method, grouped by family with robicp's rows first.
struct Slot {
  int library;  // 0 robicp, 1.. peers
  size_t method;
};

std::vector<Slot> slots(const peers::RobicpRunner& r, const std::vector<std::unique_ptr<peers::Peer>>& ps,
                        std::vector<peers::Method>& methods) {
  std::vector<Slot> out;
  const std::vector<peers::Method>& own = r.methods();
  for (size_t i = 0; i < own.size(); ++i) {
    out.push_back({0, i});
    methods.push_back(own[i]);
    if (i + 1 < own.size() && own[i + 1].family == own[i].family) continue;  // the family's last robicp row
    for (size_t p = 0; p < ps.size(); ++p)
      for (size_t j = 0; j < ps[p]->methods().size(); ++j)
        if (ps[p]->methods()[j].family == own[i].family) {
          out.push_back({static_cast<int>(p) + 1, j});
          methods.push_back(ps[p]->methods()[j]);
        }
  }
  return out;
}

peers::PeerSettings settings_of(const Options& o) {
  peers::PeerSettings settings;
  settings.max_correspondence = o.max_correspondence;
  settings.min_diff_translation = o.min_diff_translation;
  settings.min_diff_rotation = o.min_diff_rotation;
  settings.matched_stop = o.matched_stop;
  settings.threads = o.threads;
  return settings;
}

// Every row of the table from each perturbed start of pair p (seeds derived from o.seed and p): one Record
// each, and one line of registrations.csv.
void run_pair(const Options& o, const peers::Pair& pair, size_t p, peers::RobicpRunner& robicp,
              const std::vector<std::unique_ptr<peers::Peer>>& peer_list, const std::vector<Slot>& table,
              const std::vector<peers::Method>& methods, std::vector<peers::Record>& records, std::ostream& raw) {
  const std::uint64_t pseed = robicp::derive_seed(o.seed, 1000 + p);
  const robicp::Matrix3Xf ref = robicp.set_reference(pair.reference, robicp::derive_seed(pseed, 1));
  for (auto& peer : peer_list) peer->set_reference(ref, o.robicp_normals ? &robicp.reference_normals() : nullptr);
  std::fprintf(stderr, "%s %s: overlap %.2f, reference %ld points\n", pair.type.c_str(), pair.name.c_str(),
               pair.overlap, static_cast<long>(ref.cols()));
  for (int s = 0; s < o.starts; ++s) {
    const Eigen::Isometry3d initial =
        pair.truth * robicp::random_perturbation(robicp::derive_seed(pseed, 10 + static_cast<std::uint64_t>(s)));
    double filter_seconds = 0;
    const robicp::PointCloud reading =
        robicp.filter_reading(pair.reading, robicp::derive_seed(pseed, 100000 + static_cast<std::uint64_t>(s)),
                              &filter_seconds);
    for (size_t row = 0; row < table.size(); ++row) {
      const Slot& sl = table[row];
      const peers::Outcome out = sl.library == 0 ? robicp.align(sl.method, reading, initial)
                                                 : peer_list[sl.library - 1]->align(sl.method, reading.points, initial);
      peers::Record r{row, p * static_cast<size_t>(o.starts) + static_cast<size_t>(s), robicp::translation_error(pair.truth, out.transform),
                      robicp::rotation_error(pair.truth, out.transform), out.seconds,
                      sl.library == 0 ? filter_seconds : 0.0, out.iterations};
      records.push_back(r);
      raw << pair.type << ",\"" << pair.name << "\"," << s << ",\"" << methods[row].family << "\","
          << peers::label(methods[row]) << "," << r.dt << "," << r.dtheta << "," << r.seconds << ","
          << r.filter_seconds << "," << r.iterations << "\n";
    }
  }
}

// Per pair type, in order: its Markdown and CSV tables in o.out (with the peers' unmatched notes); all the
// Markdown tables on stdout.
void write_tables(const Options& o, const std::vector<peers::Method>& methods, const std::vector<std::string>& type_order,
                  const std::map<std::string, std::vector<peers::Record>>& by_type,
                  const std::vector<std::unique_ptr<peers::Peer>>& peer_list) {
  std::string notes = "\nNot matched exactly:\n";
  for (auto& peer : peer_list)
    for (const std::string& n : peer->unmatched()) notes += "- " + n + "\n";
  std::string all;
  for (const std::string& type : type_order) {
    const std::vector<peers::Row> rows = peers::summarise(methods, by_type.at(type));
    const std::string md = peers::markdown(type, rows);
    std::ofstream(o.out + "/" + type + ".md") << md << notes;
    std::ofstream(o.out + "/" + type + ".csv") << peers::csv(rows);
    all += md + "\n";
  }
  std::cout << all << notes;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  // Open3D parallelises normals and correspondence search with OpenMP's default team.
  setenv("OMP_NUM_THREADS", std::to_string(o.threads).c_str(), 1);
  omp_set_num_threads(o.threads);
  const peers::PeerSettings settings = settings_of(o);
  peers::RobicpRunner robicp(settings);
  std::vector<std::unique_ptr<peers::Peer>> peer_list;
  if (o.libraries.count("open3d")) peer_list.push_back(peers::make_open3d_peer(settings));
  if (o.libraries.count("pcl")) peer_list.push_back(peers::make_pcl_peer(settings));
#ifdef ROBICP_HAVE_SMALL_GICP
  if (o.libraries.count("small_gicp")) peer_list.push_back(peers::make_small_gicp_peer(settings));
#endif
  std::vector<peers::Method> methods;
  const std::vector<Slot> table = slots(robicp, peer_list, methods);

  std::filesystem::create_directories(o.out);
  std::ofstream raw(o.out + "/registrations.csv");
  raw << "type,pair,start,family,library,dt_m,dtheta_rad,seconds,robicp_filter_seconds,iterations\n";
  std::map<std::string, std::vector<peers::Record>> by_type;
  std::vector<std::string> type_order;
  const auto t_begin = std::chrono::steady_clock::now();
  const std::vector<peers::Pair> pairs = peers::make_pairs(o.data, o.pairs, o.seed);
  for (size_t p = 0; p < pairs.size(); ++p) {
    if (!by_type.count(pairs[p].type)) type_order.push_back(pairs[p].type);
    run_pair(o, pairs[p], p, robicp, peer_list, table, methods, by_type[pairs[p].type], raw);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
    std::fprintf(stderr, "  done pair %zu/%zu, %.0f s elapsed\n", p + 1, pairs.size(), el);
  }
  write_tables(o, methods, type_order, by_type, peer_list);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "peers: " << e.what() << "\n";
  return 1;
}
