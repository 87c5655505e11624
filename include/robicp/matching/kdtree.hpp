#pragma once
// Stage 2: a kd-tree over a cloud's positions (nanoflann), built once and queried by any number of
// registrations and threads at once (queries are const and thread-safe). The NeighbourSearch of a Reference.
#include <limits>
#include <memory>

#include "robicp/cloud.hpp"
#include "robicp/matching/neighbour_search.hpp"

namespace robicp {

class KdTree final : public NeighbourSearch {
 public:
  explicit KdTree(Matrix3Xf points, int leaf_size = 16);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  const Matrix3Xf& points() const { return points_; }
  Index size() const override { return points_.cols(); }

  // The k nearest points of `query`, closest first. Slots with no neighbour within `max_dist2`
  // (squared distance) get id -1 and distance +inf. Returns the number found.
  int knn(const float* query, int k, int* ids, float* dists2,
          float max_dist2 = std::numeric_limits<float>::infinity()) const override;

  // A search bound covering the squared distances from q to the n points `ids` (distinct), at most cap; cap
  // if one of them is -1 (fewer than n known).
  float bound_of(const float* q, const int* ids, int n,
                 float cap = std::numeric_limits<float>::infinity()) const override;

  // As knn, but seeded with candidate ids (e.g. last iteration's matches): the search starts with
  // their distances as its bound, so it prunes from the first node. Exact: same result as knn.
  int knn_seeded(const float* query, int k, const int* seed_ids, int n_seeds, int* ids, float* dists2,
                 float max_dist2 = std::numeric_limits<float>::infinity()) const;

  // Exact kNN of up to kPacket queries walked together: one visit of a node serves every query whose bound
  // still reaches its cell, which is cheaper than one walk each when the queries are close to each other.
  // Query j's answer goes to ids[j] / dists2[j] (k entries) as knn() with max_dist2[j] would give it (equal
  // distances may come in another order). Returns nothing; empty slots are -1 / +inf as in knn. If xyz is
  // given, xyz[j] receives the neighbours' coordinates: k x, then k y, then k z (+inf for an empty slot).
  void knn_packet(int count, const float* const* queries, int k, int* const* ids, float* const* dists2,
                  const float* max_dist2, float* const* xyz = nullptr) const override;

  // Whether the searches may run their AVX2 copy where the CPU has it (default; same answers as the baseline
  // copy). Process-wide, for tests and benchmarks of the baseline.
  static void allow_avx2(bool allowed);

  // kNN of every point of the tree itself (each is its own first neighbour): ids and dists2 hold k entries
  // per point, in the caller's order. Queries run in leaf order, each bounded by the answer of the nearest
  // query of the packet before (k <= 32; above, one unseeded search per point).
  void knn_all(int k, int* ids, float* dists2, float max_dist2 = std::numeric_limits<float>::infinity()) const;

 private:
  struct Impl;
  Matrix3Xf points_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robicp
