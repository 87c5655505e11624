#pragma once
// Overlap between two scans placed in a common (world) frame.
//
// Definition: the fraction of reading points whose nearest reference point lies within a distance threshold.
// Pomerleau et al. 2012 (IJRR) do not state how their overlap_<sequence>.csv matrices were computed, and no
// public code for them was found; this is the definition used by the ETH-based benchmark of Fontana et al.
// (iralabdisco/point_clouds_registration_benchmark, devel/overlap_fast.py), with the threshold optionally
// widened by the reference's local point spacing, as libpointmatcher's getOverlap() widens it by density.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/datasets/dataset.hpp"

namespace robicp {
class KdTree;
}

namespace robicp::study {

struct OverlapOptions {
  // A reading point overlaps when its nearest reference point is closer than max_distance (m) ...
  double max_distance = 0.1;
  // ... or closer than spacing_factor x that reference point's local spacing (distance to its
  // spacing_k-th nearest reference neighbour), so sparse far-range areas of a lidar scan can overlap.
  // 0 keeps the fixed threshold only.
  double spacing_factor = 0.0;
  int spacing_k = 4;
};

// A reference cloud prepared once (kd-tree, per-point thresholds) to measure many readings against it.
class OverlapReference {
 public:
  explicit OverlapReference(const Matrix3Xf& reference_world, const OverlapOptions& options = {});
  ~OverlapReference();
  OverlapReference(OverlapReference&&) noexcept;
  OverlapReference& operator=(OverlapReference&&) noexcept;

  // Fraction of the reading's finite points that overlap; 0 for an empty reading or reference.
  double overlap(const Matrix3Xf& reading_world) const;

 private:
  std::unique_ptr<KdTree> tree_;
  std::vector<float> radius2_;  // squared threshold of each reference point
  float max_radius2_ = 0;
};

// Fraction of `reading_world` points that have a reference point nearby (not symmetric).
double overlap(const PointCloud& reading_world, const PointCloud& reference_world, const OverlapOptions& options = {});

// M(r, c) = overlap of reading c against reference r, scans placed by their ground-truth poses; M(i, i) = 1.
Eigen::MatrixXd compute_overlap_matrix(const Dataset& dataset, const OverlapOptions& options = {});

// Implemented by datasets that ship an overlap matrix (the ETH datasets), laid out as compute_overlap_matrix's.
class OverlapSource {
 public:
  virtual ~OverlapSource() = default;
  virtual const Eigen::MatrixXd& overlap_matrix() const = 0;
};

}  // namespace robicp::study
