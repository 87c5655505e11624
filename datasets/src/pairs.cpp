#include "robicp/datasets/pairs.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "robicp/error.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study {

namespace {
struct Candidate {
  int reference, reading;
  double overlap;
};

std::vector<Candidate> candidates(const Eigen::MatrixXd& m, double lo, double hi, std::uint64_t seed) {
  std::vector<Candidate> out;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c)
      if (r != c && m(r, c) >= lo && m(r, c) <= hi) out.push_back({r, c, m(r, c)});
  Rng rng(seed);  // Fisher-Yates: equally close pairs are then picked in a seeded order
  for (std::size_t i = out.size(); i > 1; --i) std::swap(out[i - 1], out[rng.next() % i]);
  return out;
}

// The first unused candidate closest to `target`, or -1.
int closest(const std::vector<Candidate>& cands, const std::set<std::pair<int, int>>& used, double target) {
  int best = -1;
  double best_gap = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const Candidate& c = cands[i];
    if (used.count({std::min(c.reference, c.reading), std::max(c.reference, c.reading)})) continue;
    const double gap = std::abs(c.overlap - target);
    if (best < 0 || gap < best_gap) {
      best = static_cast<int>(i);
      best_gap = gap;
    }
  }
  return best;
}
}  // namespace

std::vector<ScanPair> select_pairs(const Dataset& dataset, const Eigen::MatrixXd& overlaps, int n_pairs,
                                   double min_overlap, double max_overlap, std::uint64_t seed) {
  if (overlaps.rows() != dataset.size() || overlaps.cols() != dataset.size())
    throw Error("select_pairs: overlap matrix is " + std::to_string(overlaps.rows()) + "x" +
                std::to_string(overlaps.cols()) + " but the dataset has " + std::to_string(dataset.size()) + " scans");
  if (n_pairs < 0 || !(min_overlap <= max_overlap))
    throw Error("select_pairs: expected n_pairs >= 0 and min_overlap <= max_overlap");
  const std::vector<Candidate> cands = candidates(overlaps, min_overlap, max_overlap, seed);
  const double bin = (max_overlap - min_overlap) / std::max(n_pairs, 1);
  std::set<std::pair<int, int>> used;
  std::vector<ScanPair> pairs;
  for (int k = 0; k < n_pairs; ++k) {
    const int i = closest(cands, used, min_overlap + (k + 0.5) * bin);
    if (i < 0) break;
    const Candidate& c = cands[static_cast<std::size_t>(i)];
    used.insert({std::min(c.reference, c.reading), std::max(c.reference, c.reading)});
    ScanPair p;
    p.reference = c.reference;
    p.reading = c.reading;
    p.overlap = c.overlap;
    p.truth = dataset.pose(c.reference).inverse() * dataset.pose(c.reading);
    pairs.push_back(p);
  }
  std::sort(pairs.begin(), pairs.end(), [](const ScanPair& a, const ScanPair& b) { return a.overlap < b.overlap; });
  return pairs;
}

std::vector<ScanPair> select_pairs(const Dataset& dataset, int n_pairs, double min_overlap, double max_overlap,
                                   std::uint64_t seed, const OverlapOptions& options) {
  if (const auto* source = dynamic_cast<const OverlapSource*>(&dataset))
    return select_pairs(dataset, source->overlap_matrix(), n_pairs, min_overlap, max_overlap, seed);
  return select_pairs(dataset, compute_overlap_matrix(dataset, options), n_pairs, min_overlap, max_overlap, seed);
}

}  // namespace robicp::study
