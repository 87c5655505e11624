#pragma once
// Consistency checks of MatchedPairs; `who` (the module name) starts every message.
#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

// Throws robicp::Error if the id/weight/normal counts differ.
void check_pair_counts(const MatchedPairs& pairs, const char* who);
// check_pair_counts, and throws if an id is out of range (one pass over the ids).
void check_pairs(const MatchedPairs& pairs, const char* who);

}  // namespace robicp
