#pragma once
// The map of scan-to-map ICP: the last scans (a moving window, by count or by distance), in the world frame,
// with their normals, randomly decimated to a maximum density. Rebuilt into a kd-tree reference per scan.
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <unordered_map>

#include "robicp/cloud.hpp"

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
  // Every kept point with its normal.
  PointCloud cloud() const;
  Index size() const { return points_; }
  int scans() const { return static_cast<int>(blocks_.size()); }
  bool empty() const { return blocks_.empty(); }

 private:
  struct Block {
    Eigen::Vector3d position;
    PointCloud points;
    std::vector<std::int64_t> cells;
  };
  std::int64_t cell_of(const Eigen::Vector3f& p) const;
  void drop_oldest();

  WindowOptions options_;
  std::uint64_t seed_;
  std::uint64_t added_ = 0;
  std::deque<Block> blocks_;
  std::unordered_map<std::int64_t, int> occupancy_;
  Index points_ = 0;
};

}  // namespace robicp::mapping
