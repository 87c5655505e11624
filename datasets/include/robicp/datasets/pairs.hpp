#pragma once
// Choosing the registration pairs of a dataset so their overlaps sample a range uniformly (the paper: 12 pairs
// per environment, overlaps spread over [40 %, 100 %]).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "robicp/datasets/dataset.hpp"
#include "robicp/datasets/overlap.hpp"

namespace robicp::study {

// n_pairs targets at the centres of n equal bins of [min_overlap, max_overlap]; for each, the unused pair
// (r != c, r as reference) whose overlaps(r, c) is closest, a pair used in either order counting as used.
// Ties are broken by a seeded shuffle. Fewer pairs when fewer qualify. Sorted by overlap, ascending;
// truth = pose(reference)^-1 * pose(reading).
std::vector<ScanPair> select_pairs(const Dataset& dataset, const Eigen::MatrixXd& overlaps, int n_pairs = 12,
                                   double min_overlap = 0.4, double max_overlap = 1.0, std::uint64_t seed = 0);

// As above with the dataset's own overlap matrix (an OverlapSource, e.g. ETH), else compute_overlap_matrix().
std::vector<ScanPair> select_pairs(const Dataset& dataset, int n_pairs = 12, double min_overlap = 0.4,
                                   double max_overlap = 1.0, std::uint64_t seed = 0,
                                   const OverlapOptions& options = {});

}  // namespace robicp::study
