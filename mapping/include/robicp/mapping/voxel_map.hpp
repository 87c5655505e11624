#pragma once
// The map's points in a voxel hash (the idea of KISS-ICP's VoxelHashMap): voxels of `cell` m, each holding at
// most `capacity` points with their normals, filled and emptied scan by scan (first in, first out) without a
// rebuild. It is its own exact neighbour search (NeighbourSearch), in the frame set by set_origin, over blocks of
// block^3 voxels (fewer lookups per query than single voxels when the search radius spans several).
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/matching/neighbour_search.hpp"

namespace robicp::mapping {

class VoxelIndex;

class VoxelMap final : public NeighbourSearch {
 public:
  VoxelMap(double cell, int capacity, int block = 2);
  ~VoxelMap() override;
  VoxelMap(const VoxelMap&) = delete;
  VoxelMap& operator=(const VoxelMap&) = delete;

  // Adds a scan (world frame, with normals): its finite points in `order`, each into its voxel if that is not
  // full. Returns how many were kept.
  Index add_scan(const PointCloud& world, const std::vector<Index>& order);
  // Removes the oldest scan's points from their voxels.
  void drop_oldest_scan();
  int scans() const { return static_cast<int>(scan_sizes_.size()); }
  std::int64_t voxels() const { return live_voxels_; }

  // The kept points, oldest scan first and each scan's in the order they were kept, with their normals.
  Eigen::Map<const Matrix3Xf> world_points() const { return columns(world_); }
  Eigen::Map<const Matrix3Xf> normals() const { return columns(normals_); }

  // The frame of the searches: points relative to `origin` (centred_on). Call it after adding or dropping
  // scans, before searching; searches and ids refer to local_points().
  void set_origin(const Eigen::Vector3d& origin);
  const Eigen::Vector3d& origin() const { return origin_; }
  const Matrix3Xf& local_points() const { return local_; }

  // NeighbourSearch: exact, by shells of voxels around the query's own until no point outside the ones
  // visited can be closer than the k-th found (or the bound).
  Index size() const override { return static_cast<Index>(point_voxel_.size()) - head_; }
  int knn(const float* query, int k, int* ids, float* dists2,
          float max_dist2 = std::numeric_limits<float>::infinity()) const override;
  float bound_of(const float* q, const int* ids, int n,
                 float cap = std::numeric_limits<float>::infinity()) const override;
  void knn_packet(int count, const float* const* queries, int k, int* const* ids, float* const* dists2,
                  const float* max_dist2, float* const* xyz = nullptr) const override;

 private:
  struct Voxel {
    std::int64_t x = 0, y = 0, z = 0;   // integer voxel coordinates (floor of world / cell)
    std::vector<std::int64_t> members;  // its points' serial numbers, at most capacity_
  };
  class Search;
  Eigen::Map<const Matrix3Xf> columns(const std::vector<float>& v) const {
    return {v.data() + 3 * head_, 3, size()};
  }
  int voxel_for(std::int64_t x, std::int64_t y, std::int64_t z);  // found or created
  void remove_point(Index slot);                                   // from its voxel
  void compact();

  double cell_;
  int capacity_;
  std::unique_ptr<VoxelIndex> index_;        // packed key -> voxel number
  std::vector<Voxel> voxel_;
  std::vector<int> free_voxels_;
  std::int64_t live_voxels_ = 0;
  // Per point, first in first out; slots [head_, end) are live. A point's serial number is its slot + dropped_.
  std::vector<float> world_, normals_;
  std::vector<int> point_voxel_, point_slot_;  // its voxel and its place among the voxel's members
  Index head_ = 0;
  std::int64_t dropped_ = 0;                   // points in slots compacted away
  std::deque<Index> scan_sizes_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Matrix3Xf local_;
  // The search's copy, block by block (set_origin): block b's voxels are cells_ [start_[b], start_[b + 1]), each
  // with its integer coordinates and its points' range of packed_ (coordinates) and packed_id_ (ids), so a block
  // is read from contiguous memory and its voxels are pruned one by one.
  struct Cell {
    std::int64_t x, y, z;
    int begin, end;
  };
  int block_;                                // voxels per block side
  std::unique_ptr<VoxelIndex> block_index_;  // packed block key -> block number
  std::vector<std::int64_t> block_xyz_;      // 3 integer block coordinates per block
  std::vector<int> start_;
  std::vector<Cell> cells_;
  Matrix3Xf packed_;
  std::vector<int> packed_id_;
  double slack_ = 0;  // how far a local point may lie outside its voxel's box (float rounding)
};

}  // namespace robicp::mapping
