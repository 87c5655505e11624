#pragma once
// The map of scan-to-map ICP: the last scans (a moving window, by count or by distance), in the world frame,
// with their normals, randomly decimated to a maximum density. Kept in a voxel map that is its own neighbour
// search, updated scan by scan (no tree to rebuild).
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <memory>

#include "robicp/cloud.hpp"
#include "robicp/mapping/voxel_map.hpp"

namespace robicp::mapping {

struct WindowOptions {
  int scans = 20;             // keep the last this many scans (0: no limit)
  double distance = 0;        // and/or those whose pose is within this distance (m) of the newest (0: off)
  double max_density = 1000;  // points per m^3 in the map (random decimation in cells of `cell` m)
  double cell = 0.2;          // so each cell keeps at most max_density * cell^3 points
};

class LocalMap {
 public:
  explicit LocalMap(WindowOptions options, std::uint64_t seed = 1);

  // Adds a scan (points with normals, world frame) taken at `pose`: its points go, in a random order, into the
  // cells that are not full yet; then scans that left the window are dropped.
  void add(const PointCloud& scan_world, const Eigen::Isometry3d& pose);
  // Every kept point with its normal (oldest scan first).
  PointCloud cloud() const;
  Index size() const { return voxels_->size(); }
  int scans() const { return static_cast<int>(positions_.size()); }
  bool empty() const { return positions_.empty(); }

  // The map as a registration's reference: its points relative to their centroid, and the search over them
  // (ids: the cloud's columns). Valid until the next add.
  struct Centred {
    PointCloud cloud;
    Eigen::Vector3d origin;
    std::shared_ptr<const NeighbourSearch> search;
  };
  Centred centred();

 private:
  WindowOptions options_;
  std::uint64_t seed_;
  std::uint64_t added_ = 0;
  std::deque<Eigen::Vector3d> positions_;  // of the scans in the window, oldest first
  std::shared_ptr<VoxelMap> voxels_;
};

}  // namespace robicp::mapping
