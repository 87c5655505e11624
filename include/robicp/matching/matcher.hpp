#pragma once
// Stage 2 settings: libpointmatcher's matchers (KDTreeMatcher, KDTreeVarDistMatcher, NullMatcher) as options of
// the loop's tracked kNN search.
#include <limits>
#include <string>
#include <vector>

#include "robicp/registry.hpp"

namespace robicp {

enum class MatcherKind {
  KDTree,         // the k nearest reference points within maxDist
  KDTreeVarDist,  // the k nearest within each reading point's own distance (its descriptor maxDistField)
  Null            // no match: a registration with it fails
};

struct MatcherOptions {
  MatcherKind kind = MatcherKind::KDTree;
  int knn = 1;                                              // matches per reading point (the paper: 3)
  float max_dist = std::numeric_limits<float>::infinity();  // KDTree: matches farther than this are dropped
  std::string max_dist_field;                               // KDTreeVarDist: the reading's 1-row descriptor
  int leaf_size = 64;  // kd-tree leaf size (64: fastest end to end, bench_register)
};

const char* matcher_name(MatcherKind kind);

// The specs of every matcher, under libpointmatcher's names.
const std::vector<ModuleSpec>& matcher_specs();

// The options of matcher `name` from its validated parameters (ConfigError for an unknown name).
MatcherOptions matcher_options(const std::string& name, const Params& params);

}  // namespace robicp
