#pragma once
// What Icp::prepare_start keeps of a start (private to the pipeline, so the public header needs no TrackedKnn).
#include <Eigen/Core>
#include <vector>

#include "matching/tracked_knn.hpp"
#include "robicp/pipeline/icp.hpp"
#include "util/parallel.hpp"

namespace robicp {

struct PreparedStart {
  const Reference* reference = nullptr;  // what it was prepared for, checked by align
  Index reading_points = 0;
  Eigen::Matrix4d initial;
  MatcherOptions matcher;
  Matrix3Xf local;      // the reading centred on the reference's origin, in spatial order (TrackedKnn)
  std::vector<Index> order;  // loop order -> reading order: local.col(j) is reading point order[j]
  Eigen::ArrayXf max_dist2;  // KDTreeVarDistMatcher: each point's squared own distance, loop order
  TrackedKnn knn;       // after its update at the start
  double seconds = 0;   // what preparing it took
  PreparedStart(const NeighbourSearch& tree, int k, float max_dist) : knn(tree, k, max_dist) {}
};

// `local` moved by p -> T (scale p) in float (the same rounding for prepare_start and the loop), in chunks on
// the caller's threads: each point alone.
inline void move_points(const Eigen::Isometry3d& T, const Matrix3Xf& local, Matrix3Xf& moved, double scale = 1) {
  const Eigen::Matrix3f R = (scale * T.linear()).cast<float>();  // scale 1: exactly T's rotation
  const Eigen::Vector3f t = T.translation().cast<float>();
  moved.resize(3, local.cols());
  parallel_ranges(local.cols(), 4 * kElementChunk, [&](Index begin, Index end) {
    auto out = moved.middleCols(begin, end - begin);
    out.noalias() = R * local.middleCols(begin, end - begin);
    out.colwise() += t;
  });
}

}  // namespace robicp
