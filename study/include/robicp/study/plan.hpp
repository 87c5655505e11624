#pragma once
// The study's plan: sources of scan pairs x filter configurations x perturbations, each registration a
// job with a stable id. Everything random derives from the plan's seed and the job id.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "robicp/datasets/dataset.hpp"
#include "robicp/study/grid.hpp"

namespace robicp::study {

struct PlanOptions {
  // "sim:structured", "sim:semi-structured", "sim:unstructured" (built-in simulator), "eth:DIR" (ETH
  // Challenging Datasets sequence folder), "list:POSEFILE" (TUM/KITTI/CSV poses + clouds),
  // "derived:CLOUD" (pairs cropped from one real scan), "pair:REF,READ,T.txt" (one pair of clouds and the
  // reading -> reference transform; it gives one pair whatever `pairs` says).
  std::vector<std::string> sources = {"sim:structured", "sim:semi-structured", "sim:unstructured"};
  int pairs = 12;             // per source, overlaps spread uniformly over [min_overlap, max_overlap]
  double min_overlap = 0.4, max_overlap = 1.0;
  int perturbations = 128;    // per pair and configuration
  int first_perturbation = 0; // the starts are [first, first + perturbations) (robicp tune's added starts)
  double max_translation = 1.0, max_angle_deg = 25.0;  // the paper's perturbation
  GridSize grid;
  std::vector<std::string> filters;  // subset of the paper's 14 names; empty = all
  // Explicit filter configurations, used instead of `grid` and `filters` when not empty (robicp tune's
  // coarse and refined stages). Plans without them keep their text and job ids.
  std::vector<FilterConfig> configs;
  std::string config;                // pipeline YAML file; empty = the paper's Table II
  bool small_scans = false;          // simulator: coarse scans (tests, smoke)
  int sim_scans = 35;                // simulator: poses per environment
  std::uint64_t seed = 1;
};

// "smoke" (about a minute on 2 cores), "quick" (about 20 minutes), "paper" (2 359 296 registrations).
PlanOptions preset(const std::string& name);

// One pair of scans of a source, loaded on demand.
struct StudyPair {
  std::string dataset, environment;
  int reference = 0, reading = 0;
  double overlap = 0;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();  // reading -> reference
  std::function<PointCloud()> load_reference, load_reading;
};

struct JobKey {
  int pair = 0;          // global pair index (source-major)
  int config = 0;        // index in configs()
  int perturbation = 0;  // index in [0, perturbations)
};

class Plan {
 public:
  explicit Plan(PlanOptions options);
  const PlanOptions& options() const { return options_; }
  const std::vector<FilterConfig>& configs() const { return configs_; }
  int pair_count() const { return pair_count_; }
  std::int64_t jobs_per_pair() const { return static_cast<std::int64_t>(configs_.size()) * options_.perturbations; }
  std::int64_t size() const { return pair_count() * jobs_per_pair(); }

  // Job ids are pair-major, so the jobs of one pair (which share its preprocessing) are contiguous.
  std::int64_t job_id(const JobKey& k) const;
  JobKey job(std::int64_t id) const;
  // The initial estimate of a perturbation: T_gt * P, P seeded by (plan seed, pair, perturbation) so that
  // every filter configuration starts from the same 128 poses.
  Eigen::Isometry3d initial(const StudyPair& pair, int pair_index, int perturbation) const;

  // Resolves the pairs of every source (loads poses, selects pairs by overlap). Throws robicp::Error if a
  // source cannot give `pairs` pairs.
  std::vector<StudyPair> resolve_pairs() const;
  // A canonical text of the options: stored with the results, compared on resume.
  std::string to_text() const;

 private:
  PlanOptions options_;
  std::vector<FilterConfig> configs_;
  int pair_count_ = 0;
};

}  // namespace robicp::study
