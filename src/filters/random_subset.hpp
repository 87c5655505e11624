#pragma once
// Helper of the random subsampling filters: m distinct columns of n, uniformly.
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/util/random.hpp"

namespace robicp {

// min(m, n) distinct indices of [0, n), uniformly (partial Fisher-Yates), in increasing order.
std::vector<Index> random_subset(Index n, Index m, Rng& rng);

}  // namespace robicp
