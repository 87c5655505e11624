// Consistency checks of the matched pairs handed to an error minimizer.
#include "pair_checks.hpp"

#include <algorithm>
#include <climits>
#include <string>

#include "robicp/error.hpp"

namespace robicp {

namespace {

// Throws if some id is outside [0, size).
void check_ids(const std::vector<int>& ids, Index size, const char* who, const char* cloud) {
  int lo = INT_MAX, hi = INT_MIN;
  for (const int v : ids) {  // integer min/max: vectorises
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!ids.empty() && (lo < 0 || hi >= size))
    throw Error(std::string(who) + ": a " + cloud + " id is out of range (ids span [" + std::to_string(lo) + ", " +
                std::to_string(hi) + "], cloud has " + std::to_string(size) + " points)");
}

}  // namespace

void check_pair_counts(const MatchedPairs& pairs, const char* who) {
  const size_t n = pairs.reading_ids.size();
  if (pairs.reference_ids.size() != n || static_cast<size_t>(pairs.weights.size()) != n)
    throw Error(std::string(who) + ": " + std::to_string(n) + " reading ids but " +
                std::to_string(pairs.reference_ids.size()) + " reference ids and " +
                std::to_string(pairs.weights.size()) + " weights");
  if (pairs.reference_normals && pairs.reference_normals->cols() != pairs.reference.cols())
    throw Error(std::string(who) + ": the reference has " + std::to_string(pairs.reference.cols()) + " points but " +
                std::to_string(pairs.reference_normals->cols()) + " normals");
}

void check_pairs(const MatchedPairs& pairs, const char* who) {
  check_pair_counts(pairs, who);
  check_ids(pairs.reading_ids, pairs.reading.cols(), who, "reading");
  check_ids(pairs.reference_ids, pairs.reference.cols(), who, "reference");
}

}  // namespace robicp
