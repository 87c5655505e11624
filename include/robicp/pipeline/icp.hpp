#pragma once
// The ICP pipeline: composes the four stages and the checkers, runs the loop, returns a Result.
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robicp/checkers/transformation_checker.hpp"
#include "robicp/cloud.hpp"
#include "robicp/filters/data_filter.hpp"
#include "robicp/matching/kdtree.hpp"
#include "robicp/matching/matcher.hpp"
#include "robicp/matching/neighbour_search.hpp"
#include "robicp/minimizers/error_minimizer.hpp"
#include "robicp/outliers/outlier_filter.hpp"
#include "robicp/pipeline/observer.hpp"
#include "robicp/pipeline/reporting.hpp"

namespace robicp {

struct Pipeline {
  std::vector<std::shared_ptr<const DataFilter>> reading_filters;
  std::vector<std::shared_ptr<const DataFilter>> reference_filters;
  MatcherOptions matcher;
  std::vector<std::shared_ptr<const OutlierFilter>> outlier_filters;
  std::shared_ptr<const ErrorMinimizer> minimizer;
  std::vector<std::shared_ptr<const TransformationChecker>> checkers;
  Inspection inspection;  // the config's inspector: and logger:, for the command's output; the loop ignores them
  Logging logging;
};

enum class Status { Converged, MaxIterations, Failed };
const char* to_string(Status s);

// Wall time of each stage, seconds.
struct StageTimes {
  double filter_reading = 0, filter_reference = 0, kdtree = 0;
  double matching = 0, outliers = 0, minimization = 0, checking = 0;
  double total = 0;
};

// The registration maps a reading point p to transform * (scale * p). Only a similarity minimizer
// (PointToPointSimilarityErrorMinimizer) makes scale differ from 1; transform is always rigid.
struct Result {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // reading -> reference (the rigid part)
  double scale = 1;                                             // uniform scale, applied before transform
  // Covariance of the estimate (the *WithCov minimizers, from their last step; else empty), 6x6 in the order
  // (rx, ry, rz [rad], tx, ty, tz [m]) of the left perturbation xi: true transform = exp(xi) * transform, in
  // the reference frame, rotating about its origin.
  std::optional<Matrix6d> covariance;
  Status status = Status::Failed;
  int iterations = 0;
  int refined_at = 0;       // iterations done when coarse-to-fine filters switched to fine (0: never)
  bool degenerate = false;  // the minimizer found an unobservable direction (plane, corridor)
  std::string message;      // why it stopped, failed, or what was degenerate
  double inlier_ratio = 0;  // matches with weight > 0 / matches, last iteration
  Index reading_points = 0, reference_points = 0;  // after the data filters
  Index knn_searches = 0;   // kd-tree searches (the rest of the kNN queries were answered by tracking)
  StageTimes times;
  bool ok() const { return status != Status::Failed; }
  Eigen::Matrix4d matrix() const;  // the full map [scale R | t] as a homogeneous 4x4
};

// A filtered reference with its neighbour search (a kd-tree, or a map's own): built once, shared by any number
// of registrations (and threads). Points are stored relative to `origin` (the reference centroid, or a map's
// origin) for numerical conditioning; the search's ids are the cloud's columns.
struct Reference {
  PointCloud cloud;               // filtered, centred on origin
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::shared_ptr<const NeighbourSearch> search;
  double filter_seconds = 0, kdtree_seconds = 0;
};

// A start prepared for many registrations (Icp::prepare_start): the reading in the matcher's order and the
// first iteration's matches from the start. They depend on the reading, the reference, the start and the
// matcher only, not on the outlier filters, minimizer or checkers, so a sweep over those (the study's filter
// configurations, a parameter tuning) registers one start many times with one tree search for its first
// iteration. Opaque and immutable: it may be shared by threads and by every Icp with the same matcher.
struct PreparedStart;

class Icp {
 public:
  explicit Icp(Pipeline pipeline);
  const Pipeline& pipeline() const { return pipeline_; }
  // Threads one registration may use (0: every core; default 1): both clouds' filters at once, the kNN of
  // the filters and of the loop in fixed chunks. The results are the same bits for every thread count.
  void set_threads(int threads);
  int threads() const { return threads_; }
  // The matcher's maximum distance (m) of the registrations that follow: a gate adapted between calls (the
  // mapper's adaptive gate). Not thread-safe with align.
  void set_max_distance(double max_dist);

  // Stage 1 on the reference, then the kd-tree. Throws robicp::Error if the minimizer needs normals that
  // the reference filters do not produce, or the filtered reference is empty.
  std::shared_ptr<const Reference> prepare_reference(PointCloud reference, std::uint64_t seed = 1) const;
  // The kd-tree of a reference that is already filtered (e.g. a map whose points carry their normals).
  std::shared_ptr<const Reference> index_reference(PointCloud filtered_reference) const;
  // A reference searched by `search` (no kd-tree): `centred` is the filtered reference relative to `origin`,
  // its columns the search's ids (e.g. a map that keeps its own index). The same checks as index_reference.
  std::shared_ptr<const Reference> reference_of(PointCloud centred, const Eigen::Vector3d& origin,
                                                std::shared_ptr<const NeighbourSearch> search) const;
  // Stage 1 on the reading.
  PointCloud filter_reading(PointCloud reading, std::uint64_t seed = 2, double* seconds = nullptr) const;
  // Registers a filtered reading onto a prepared reference from `initial` (reading -> reference). Throws
  // robicp::Error if the reference lacks the normals this pipeline needs (one prepared by another pipeline).
  // Thread-safe: many alignments may run at once on one Icp and one Reference.
  // `start`, if given, is prepare_start's result for the same reading, reference, initial and matcher (checked:
  // robicp::Error otherwise): the same result as without it, minus the first search.
  // `observer`, if given, sees every iteration (IterationView).
  Result align(const PointCloud& filtered_reading, const Reference& reference,
               const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(), const PreparedStart* start = nullptr,
               const IterationObserver* observer = nullptr) const;
  // Prepares `initial` for any number of align calls on this reading and reference (see PreparedStart).
  std::shared_ptr<const PreparedStart> prepare_start(const PointCloud& filtered_reading, const Reference& reference,
                                                     const Eigen::Isometry3d& initial) const;
  // Filters the reading and aligns it on a prepared reference; the times include the reading's filters.
  // With the same seed, the registration operator() does after preparing the reference with reference_seed.
  Result register_reading(const PointCloud& reading, const Reference& reference,
                          const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(), std::uint64_t seed = 1,
                          const IterationObserver* observer = nullptr) const;
  // All of it: filters both clouds (at once, given two threads), builds the tree, aligns (`observer` as align).
  Result operator()(const PointCloud& reading, const PointCloud& reference,
                    const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity(), std::uint64_t seed = 1,
                    const IterationObserver* observer = nullptr) const;
  // The seeds operator() and register_reading give prepare_reference and filter_reading for their own seed.
  static std::uint64_t reference_seed(std::uint64_t seed);
  static std::uint64_t reading_seed(std::uint64_t seed);

 private:
  // Throws robicp::Error if the minimizer or an outlier filter needs normals that `reference` does not have.
  void require_reference_normals(const PointCloud& reference) const;
  // `order`, if not empty, is spatial_order of the reading's points (computed beside the reference's tree).
  std::shared_ptr<PreparedStart> make_start(const PointCloud& filtered_reading, const Reference& reference,
                                            const Eigen::Isometry3d& initial, std::vector<Index> order = {}) const;
  Result align_in_order(const PointCloud& filtered_reading, const Reference& reference,
                        const Eigen::Isometry3d& initial, const PreparedStart* start,
                        const IterationObserver* observer, std::vector<Index> order) const;
  Pipeline pipeline_;
  int threads_ = 1;
  bool needs_point_to_plane_ = false;
  bool needs_match_statistics_ = false;  // a checker reads the matches' fraction and RMS distance
  MatchNeeds match_needs_;               // what the outlier filters read of the pairs, over all of them
};

}  // namespace robicp
