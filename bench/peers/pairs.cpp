// The benchmark's pairs: derived pairs cut from real sample scans (exact truth), and simulated pairs from
// each of the paper's three environment types, a few poses apart.
#include "peers.hpp"
#include "robicp/datasets/derived_pair.hpp"
#include "robicp/datasets/pairs.hpp"
#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/io/io.hpp"
#include "robicp/util/random.hpp"

namespace peers {

namespace rs = robicp::study;

namespace {
void add_derived(const std::string& data_dir, int count, std::uint64_t seed, std::vector<Pair>& out) {
  const char* scans[] = {"indoor-cloud_0.vtk", "outdoor-cloud.00000.vtk", "indoor-cloud_1.vtk",
                         "outdoor-cloud.00001.vtk"};
  for (int i = 0; i < count && i < 4; ++i) {
    const std::string file = scans[i];
    rs::DerivedPairOptions o;
    o.overlap = 0.75;        // middle of the paper's 40-100 % range, upper half
    o.range_noise = 0.01;    // like the simulator's lidar
    o.seed = robicp::derive_seed(seed, 100 + static_cast<std::uint64_t>(i));
    rs::DerivedPair d = rs::derive_pair(robicp::read_cloud(data_dir + "/libpointmatcher/" + file), o);
    out.push_back({"derived", file, std::move(d.reference), std::move(d.reading), d.truth, d.overlap});
  }
}

void add_simulated(rs::Environment env, int count, std::uint64_t seed, std::vector<Pair>& out) {
  const rs::SimulatedDataset ds(env, robicp::derive_seed(seed, 200 + static_cast<std::uint64_t>(env)));
  // Pairs whose simulated overlap lies in 60-90 %: a few poses apart along the walk.
  for (const robicp::study::ScanPair& p : rs::select_pairs(ds, count, 0.6, 0.9, seed)) {
    const std::string name = "scans " + std::to_string(p.reference) + "<-" + std::to_string(p.reading);
    out.push_back({ds.name(), name, ds.scan(p.reference), ds.scan(p.reading), p.truth, p.overlap});
  }
}
}  // namespace

std::vector<Pair> make_pairs(const std::string& data_dir, int pairs_per_type, std::uint64_t seed) {
  std::vector<Pair> out;
  add_derived(data_dir, pairs_per_type, seed, out);
  for (rs::Environment e : {rs::Environment::Structured, rs::Environment::SemiStructured,
                            rs::Environment::Unstructured})
    add_simulated(e, pairs_per_type, seed, out);
  return out;
}

}  // namespace peers
