#include "robicp/study/plan.hpp"

#include <cmath>
#include <sstream>

#include "robicp/datasets/cloud_pair.hpp"
#include "robicp/datasets/derived_pair.hpp"
#include "robicp/datasets/eth.hpp"
#include "robicp/datasets/overlap.hpp"
#include "robicp/datasets/pairs.hpp"
#include "robicp/datasets/perturbation.hpp"
#include "robicp/datasets/scan_list.hpp"
#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"
#include "robicp/io/io.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study {

PlanOptions preset(const std::string& name) {
  PlanOptions o;
  if (name == "paper") return o;
  if (name == "quick") {
    o.pairs = 4;
    o.perturbations = 8;
    o.grid = GridSize{2, 8, 6};
    o.sim_scans = 20;
    return o;
  }
  if (name == "smoke") {
    o.pairs = 2;
    o.perturbations = 32;
    o.grid = GridSize{1, 2, 2};
    o.small_scans = true;
    o.sim_scans = 10;
    return o;
  }
  throw Error("unknown preset '" + name + "'; valid: smoke, quick, paper");
}

Plan::Plan(PlanOptions options) : options_(std::move(options)) {
  if (options_.sources.empty()) throw Error("the plan has no source of scans");
  if (options_.pairs < 1 || options_.perturbations < 1) throw Error("pairs and perturbations must be >= 1");
  for (const FilterConfig& c : options_.configs.empty() ? paper_grid(options_.grid) : options_.configs) {
    bool keep = options_.filters.empty() || !options_.configs.empty();
    for (const auto& f : options_.filters) keep |= f == c.filter;
    if (keep) configs_.push_back(c);
  }
  for (const auto& f : options_.filters) paper_filter(f, 1.0);  // throws, listing valid names, if unknown
  for (const auto& c : options_.configs) paper_filter(c.filter, 1.0);
  if (configs_.empty()) throw Error("the plan has no filter configuration");
  for (const auto& src : options_.sources) pair_count_ += src.rfind("pair:", 0) == 0 ? 1 : options_.pairs;
}

std::int64_t Plan::job_id(const JobKey& k) const {
  return (static_cast<std::int64_t>(k.pair) * static_cast<std::int64_t>(configs_.size()) + k.config) *
             options_.perturbations + k.perturbation;
}

JobKey Plan::job(std::int64_t id) const {
  JobKey k;
  k.perturbation = static_cast<int>(id % options_.perturbations);
  id /= options_.perturbations;
  k.config = static_cast<int>(id % static_cast<std::int64_t>(configs_.size()));
  k.pair = static_cast<int>(id / static_cast<std::int64_t>(configs_.size()));
  return k;
}

Eigen::Isometry3d Plan::initial(const StudyPair& pair, int pair_index, int perturbation) const {
  const std::uint64_t seed =
      derive_seed(derive_seed(options_.seed, 1000 + pair_index), options_.first_perturbation + perturbation);
  return pair.truth * random_perturbation(seed, options_.max_translation, options_.max_angle_deg);
}

namespace {
std::vector<StudyPair> pairs_of(std::shared_ptr<const Dataset> ds, const PlanOptions& o, std::uint64_t seed) {
  std::vector<StudyPair> out;
  // Overlap threshold widened by the local point spacing, so sparse far-range returns can overlap.
  const OverlapOptions measure{0.1, 2.0, 4};
  for (const ScanPair& p : select_pairs(*ds, o.pairs, o.min_overlap, o.max_overlap, seed, measure)) {
    StudyPair s;
    s.dataset = ds->name();
    s.environment = to_string(ds->environment());
    s.reference = p.reference;
    s.reading = p.reading;
    s.overlap = p.overlap;
    s.truth = p.truth;
    s.load_reference = [ds, i = p.reference] { return ds->scan(i); };
    s.load_reading = [ds, i = p.reading] { return ds->scan(i); };
    out.push_back(std::move(s));
  }
  return out;
}

// Pairs cropped from one scan, at overlaps evenly spread over the range.
std::vector<StudyPair> derived_pairs(const std::string& path, const PlanOptions& o, std::uint64_t seed) {
  auto scan = std::make_shared<const PointCloud>(read_cloud(path));
  std::vector<StudyPair> out;
  for (int i = 0; i < o.pairs; ++i) {
    DerivedPairOptions d;
    d.overlap = o.min_overlap + (o.max_overlap - o.min_overlap) * (i + 0.5) / o.pairs;
    d.range_noise = 0.01;
    d.seed = derive_seed(seed, i);
    auto pair = std::make_shared<const DerivedPair>(derive_pair(*scan, d));
    StudyPair s;
    s.dataset = "derived:" + path;
    s.environment = to_string(Environment::Unknown);
    s.reference = 2 * i;
    s.reading = 2 * i + 1;
    s.overlap = pair->overlap;
    s.truth = pair->truth;
    s.load_reference = [pair] { return pair->reference; };
    s.load_reading = [pair] { return pair->reading; };
    out.push_back(std::move(s));
  }
  return out;
}

// The user's pair of clouds with its known transform (a pair without one has no ground truth to study).
std::vector<StudyPair> cloud_pair(const std::string& arg) {
  const CloudPair files = parse_cloud_pair(arg);
  const std::optional<Eigen::Isometry3d> truth = cloud_pair_truth(files);
  if (!truth)
    throw Error("source 'pair:" + arg + "' has no transform (pair:REF,READ,T.txt); `robicp tune` finds one by consensus");
  StudyPair s;
  s.dataset = "pair:" + arg;
  s.environment = to_string(Environment::Unknown);
  s.reading = 1;
  s.truth = *truth;
  const OverlapOptions measure{0.1, 2.0, 4};
  PointCloud world = read_cloud(files.reading);
  world.transform(*truth);
  s.overlap = overlap(world, read_cloud(files.reference), measure);
  s.load_reference = [f = files.reference] { return read_cloud(f); };
  s.load_reading = [f = files.reading] { return read_cloud(f); };
  return {s};
}

std::shared_ptr<const Dataset> simulated(const std::string& env, const PlanOptions& o, std::uint64_t seed) {
  const Environment e = env == "structured" ? Environment::Structured
                        : env == "semi-structured" ? Environment::SemiStructured
                        : env == "unstructured" ? Environment::Unstructured
                                                : throw Error("unknown simulated environment '" + env +
                                                              "'; valid: structured, semi-structured, unstructured");
  SimOptions so = o.small_scans ? SimOptions::small() : SimOptions{};
  so.scans = o.sim_scans;
  return make_simulated_dataset(e, seed, so);
}
}  // namespace

std::vector<StudyPair> Plan::resolve_pairs() const {
  std::vector<StudyPair> all;
  for (size_t s = 0; s < options_.sources.size(); ++s) {
    const std::string& src = options_.sources[s];
    const auto colon = src.find(':');
    const std::string kind = src.substr(0, colon), arg = colon == std::string::npos ? "" : src.substr(colon + 1);
    const std::uint64_t seed = derive_seed(options_.seed, s);
    std::vector<StudyPair> pairs;
    if (kind == "sim") pairs = pairs_of(simulated(arg, options_, seed), options_, seed);
    else if (kind == "eth") pairs = pairs_of(std::make_shared<EthDataset>(arg), options_, seed);
    else if (kind == "list") pairs = pairs_of(std::make_shared<ScanListDataset>(arg), options_, seed);
    else if (kind == "derived") pairs = derived_pairs(arg, options_, seed);
    else if (kind == "pair") pairs = cloud_pair(arg);
    else throw Error("unknown source '" + src + "'; valid kinds: sim:ENV, eth:DIR, list:POSEFILE, derived:CLOUD, pair:REF,READ,T.txt");
    if (kind != "pair" && static_cast<int>(pairs.size()) != options_.pairs)
      throw Error("source '" + src + "' gives " + std::to_string(pairs.size()) + " pairs with overlap in [" +
                  std::to_string(options_.min_overlap) + ", " + std::to_string(options_.max_overlap) + "], the plan needs " +
                  std::to_string(options_.pairs));
    all.insert(all.end(), pairs.begin(), pairs.end());
  }
  return all;
}

std::string Plan::to_text() const {
  std::ostringstream s;
  s.precision(17);
  const PlanOptions& o = options_;
  s << "sources:";
  for (const auto& x : o.sources) s << " " << x;
  s << "\npairs: " << o.pairs << "\noverlap: " << o.min_overlap << " " << o.max_overlap << "\nperturbations: "
    << o.perturbations << "\nperturbation: " << o.max_translation << " m " << o.max_angle_deg << " deg\ngrid: " << o.grid.z1
    << " " << o.grid.z2 << " " << o.grid.linear << "\nfilters:";
  for (const auto& f : o.filters) s << " [" << f << "]";
  if (o.first_perturbation != 0) s << "\nfirst_perturbation: " << o.first_perturbation;
  if (!o.configs.empty()) {
    s << "\nconfigs:";
    for (const auto& c : o.configs) s << " [" << c.filter << " " << c.parameter << "]";
  }
  s << "\nconfig: " << o.config << "\nsmall_scans: " << o.small_scans << "\nsim_scans: " << o.sim_scans
    << "\nseed: " << o.seed << "\njobs: " << size() << "\n";
  return s.str();
}

}  // namespace robicp::study
