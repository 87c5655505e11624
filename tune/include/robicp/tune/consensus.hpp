#pragma once
// A reference transform for a pair of scans without ground truth: the final on which the most registrations,
// from many filters and perturbed starts, agree, refined by registering again from it.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/study/grid.hpp"

namespace robicp::tune {

struct ConsensusOptions {
  int starts = 16;                 // perturbed starts around `initial`
  double max_translation = 1.0, max_angle_deg = 25.0;  // their spread (the paper's perturbation by default)
  std::vector<study::FilterConfig> filters;  // empty: the 14 paper filters at Table III's "All" parameter
  std::string config;              // base pipeline YAML file (as PlanOptions::config); empty: the paper's Table II
  double tolerance_m = 0.05, tolerance_deg = 1.0;  // two finals agree within this
  std::uint64_t seed = 1;
  int threads = 0;                 // 0: all cores
};

struct Consensus {
  Eigen::Isometry3d transform;     // reading -> reference, refined
  int agreeing = 0, total = 0;     // registrations within tolerance of it / run
  double share() const { return total ? double(agreeing) / total : 0; }
};

// Registers `reading` onto `reference` with every filter from every start (initial * a random perturbation
// of the options' spread, seeded), takes the mode of the finals (the one with the most finals within
// tolerance, of the most filters), registers again from it with the filters that landed there and returns
// the chordal mean of those refined finals that agree within a quarter of the tolerance (their own mode, so
// that a filter biased by outliers, e.g. L2, does not pull it). `agreeing` counts the first registrations within tolerance of
// the result, `total` all of them (failed ones included). The same bits for every thread count.
// Throws robicp::Error when there is no consensus (a share would be meaningless): no two registrations agree,
// or the refined transform is within tolerance of fewer than two; so a result has agreeing >= 2. Throws
// ConfigError for an unknown filter or config.
Consensus consensus_transform(const PointCloud& reference, const PointCloud& reading,
                              const Eigen::Isometry3d& initial, const ConsensusOptions& options);

}  // namespace robicp::tune
