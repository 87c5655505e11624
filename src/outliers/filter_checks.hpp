#pragma once
// Checks shared by the outlier filters' constructors and apply().
#include <Eigen/Core>
#include <limits>
#include <string>

#include "robicp/error.hpp"
#include "robicp/outliers/outlier_filter.hpp"

namespace robicp::filter_checks {

// Throws unless weights and errors have the same size; true if there is nothing to do.
inline bool nothing_to_do(const char* module, const Eigen::ArrayXf& errors, const Eigen::ArrayXf& weights) {
  if (weights.size() != errors.size())
    throw Error(std::string(module) + ": " + std::to_string(weights.size()) + " weights for " +
                std::to_string(errors.size()) + " errors");
  return errors.size() == 0;
}

inline void require(bool ok, const std::string& module, const std::string& what) {
  if (!ok) throw ConfigError(module + ": " + what);
}

inline float to_float_threshold(double t) {
  return t >= static_cast<double>(std::numeric_limits<float>::max()) ? std::numeric_limits<float>::infinity()
                                                                     : static_cast<float>(t);
}

// The pairs of this iteration, or robicp::Error if the loop gave none (a filter with match needs run outside it).
inline const MatchView& matches_of(const char* module, const OutlierState& state, Eigen::Index pairs) {
  const MatchView* v = state.matches;
  if (!v || !v->reading_ids || !v->reference_ids || static_cast<Eigen::Index>(v->reading_ids->size()) != pairs)
    throw Error(std::string(module) + ": needs the matched pairs of the iteration (OutlierState::matches)");
  return *v;
}

}  // namespace robicp::filter_checks
