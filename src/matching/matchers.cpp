// The matchers' specs (libpointmatcher's MatchersImpl.h names, defaults and ranges) and their options.
#include "robicp/matching/matcher.hpp"

namespace robicp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// robicp caps knn at 64 (the tracked search's bound; libpointmatcher's is 2^31 - 1).
ParamSpec knn_param() { return int_param("knn", 1, "number of matches per reading point", 1, 64); }
// The search is exact: epsilon > 0 lets libpointmatcher return neighbours up to (1 + epsilon) times farther.
ParamSpec epsilon_param() {
  return double_param("epsilon", 0,
                      "approximation of libpointmatcher's search, accepted; robicp's search is exact, so its "
                      "answer is the one of epsilon = 0 (the same or closer neighbours)",
                      0, kInf);
}
ParamSpec search_type_param() {
  return int_param("searchType", 1,
                   "libpointmatcher's search structure (0 brute force, 1 and 2 kd-trees), accepted; "
                   "robicp always uses its exact kd-tree",
                   0, 2);
}
ParamSpec leaf_size_param() {
  return int_param("leafSize", 64, "kd-tree leaf size (points per leaf at most)", 1, 1000);
}
}  // namespace

const char* matcher_name(MatcherKind kind) {
  switch (kind) {
    case MatcherKind::KDTree: return "KDTreeMatcher";
    case MatcherKind::KDTreeVarDist: return "KDTreeVarDistMatcher";
    case MatcherKind::Null: return "NullMatcher";
  }
  return "?";
}

const std::vector<ModuleSpec>& matcher_specs() {
  static const std::vector<ModuleSpec> specs = {
      {"KDTreeMatcher",
       "k nearest reference points of each reading point (exact kd-tree search)",
       {knn_param(), epsilon_param(), search_type_param(),
        double_param("maxDist", kInf, "matches farther than this (m) are dropped", 0, kInf), leaf_size_param()}},
      {"KDTreeVarDistMatcher",
       "k nearest reference points of each reading point within that point's own distance, read from the "
       "reading's descriptor maxDistField (exact kd-tree search)",
       {knn_param(), epsilon_param(), search_type_param(),
        string_param("maxDistField", "maxSearchDist",
                     "the reading's 1-row descriptor giving each point's maximum match distance (m)"),
        leaf_size_param()}},
      {"NullMatcher", "No match at all (as libpointmatcher's): a registration with it fails", {}},
  };
  return specs;
}

MatcherOptions matcher_options(const std::string& name, const Params& p) {
  MatcherOptions m;
  if (name == "NullMatcher") {
    m.kind = MatcherKind::Null;
    return m;
  }
  if (name != "KDTreeMatcher" && name != "KDTreeVarDistMatcher") throw ConfigError("unknown matcher '" + name + "'");
  m.knn = static_cast<int>(p.get_int("knn"));
  m.leaf_size = static_cast<int>(p.get_int("leafSize"));
  if (name == "KDTreeMatcher") {
    m.max_dist = static_cast<float>(p.get_double("maxDist"));
  } else {
    m.kind = MatcherKind::KDTreeVarDist;
    m.max_dist_field = p.get_string("maxDistField");
  }
  return m;
}

}  // namespace robicp
