#pragma once
// Stage 2's search of a reference, as the ICP loop uses it (TrackedKnn): exact k nearest neighbours of query
// points in the reference's own (centred) frame. KdTree implements it for a cloud indexed once; a map that
// changes between registrations (robicp map's voxel map) implements it without a tree. Queries are const and
// thread-safe; an implementation must not change while a registration searches it.
#include <algorithm>
#include <limits>

#include "robicp/cloud.hpp"

namespace robicp {

class NeighbourSearch {
 public:
  static constexpr int kPacket = 8;  // queries of one knn_packet call, at most
  virtual ~NeighbourSearch() = default;

  // Points searched; ids are 0 .. size() - 1.
  virtual Index size() const = 0;

  // The k nearest points of `query`, closest first, among those with squared distance below `max_dist2`
  // (strictly; computed in float as (dx^2 + dy^2) + dz^2). Empty slots get id -1 and distance +inf. Returns
  // the number found. Exact: the answer's distances are those of a brute-force search (equal ones in any order).
  virtual int knn(const float* query, int k, int* ids, float* dists2,
                  float max_dist2 = std::numeric_limits<float>::infinity()) const = 0;

  // A search bound covering the squared distances from q to the n points `ids` (distinct), at most cap; cap
  // if one of them is -1 (fewer than n known).
  virtual float bound_of(const float* q, const int* ids, int n,
                         float cap = std::numeric_limits<float>::infinity()) const = 0;

  // kNN of up to kPacket queries at once: query j's answer goes to ids[j] / dists2[j] (k entries) as knn() with
  // max_dist2[j] gives it (equal distances may come in another order). If xyz is given, xyz[j] receives the
  // neighbours' coordinates: k x, then k y, then k z (+inf for an empty slot).
  virtual void knn_packet(int count, const float* const* queries, int k, int* const* ids, float* const* dists2,
                          const float* max_dist2, float* const* xyz = nullptr) const = 0;

  // A search bound just above squared distance d2 (float rounding margin), so that a search bounded by it
  // still finds every point at d2.
  static float bound_covering(float d2) { return d2 * (1 + 1e-5f) + std::numeric_limits<float>::min(); }

 protected:
  // bound_of over the searched points' coordinates.
  static float bound_of_points(const Matrix3Xf& points, const float* q, const int* ids, int n, float cap) {
    const Eigen::Map<const Eigen::Vector3f> qv(q);
    float worst = 0;
    for (int j = 0; j < n; ++j) {
      if (ids[j] < 0) return cap;  // fewer than n candidates: no bound
      worst = std::max(worst, (points.col(ids[j]) - qv).squaredNorm());
    }
    return std::min(cap, bound_covering(worst));
  }
};

}  // namespace robicp
