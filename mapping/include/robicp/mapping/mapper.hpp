#pragma once
// Scan-to-map ICP mapping (lidar odometry with a local map), the paper's indoor-outdoor test: each scan is
// registered to the moving-window map from a prior (constant velocity, or odometry), then added to it.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robicp/mapping/adaptive_gate.hpp"
#include "robicp/mapping/local_map.hpp"
#include "robicp/pipeline/icp.hpp"
#include "robicp/pipeline/trace.hpp"

namespace robicp::mapping {

// How a scan's registration searches the map: a kd-tree built over it per scan, or the voxel map's own exact
// search (no tree; the same neighbours). The tree's build grows with the map, the voxel search does not: on the
// simulated route the tree is 1.5x faster with the 20-scan window (40-80 k points) and 2.3x slower by the end of
// an --offline run (757 k points), the two even near 100 k points. Auto picks by the map's size at each scan.
enum class MapSearch { Auto, KdTree, Voxels };
constexpr Index kVoxelSearchAbove = 100000;  // MapSearch::Auto: map points above which the voxel search is used

struct MapperOptions {
  WindowOptions window;
  MapSearch search = MapSearch::Auto;
  // A registration that moves the scan farther than this from its prior is rejected (kept at the prior, not
  // added to the map): a diverged ICP must not poison the map.
  double max_correction_m = 2.0, max_correction_deg = 30;
  // The constant-velocity prior repeats at most this motion per scan, so a bad registration cannot make
  // the next prior run away.
  double max_speed_m = 2.0;
  std::uint64_t seed = 1;
  int threads = 1;  // of each scan's registration (Icp::set_threads; 0: every core): the same map for any count
  int trace_scan = -1;  // the scan whose registration is recorded iteration by iteration (Mapper::traced)
  // The matcher's maxDist from how wrong the prior has been (AdaptiveGate) instead of the pipeline's.
  std::optional<GateOptions> gate;
  // Motion-compensate each scan that has per-point times (deskew.hpp) with the last motion, before filtering.
  bool deskew = false;
};

// One scan's registration onto the map, recorded (MapperOptions::trace_scan): for `map --view`.
struct TracedScan {
  int index = 0;
  RegistrationTrace trace;
  Result result;
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  Matrix3Xf map_points;  // the map it was registered onto (world frame)
};

// What happened to one scan.
struct ScanRecord {
  int index = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();   // scanner -> world, after registration
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();  // where the prior put it
  int iterations = 0;
  double gate = 0;           // the matcher's maxDist of this registration (m; 0: the pipeline's)
  bool deskewed = false;
  std::string status;        // converged, max-iterations, failed, rejected (moved too far), first
  bool degenerate = false;
  std::string message;       // the registration's (why it failed, what was degenerate)
  double seconds = 0;        // filtering + map indexing + registration + insertion
  Index reading_points = 0, map_points = 0;  // map size when the scan was registered
};

class Mapper {
 public:
  // The pipeline's reading filters prepare each scan for registration; if they give normals, that same cloud
  // goes into the map, else the reference filters (which must give normals) prepare it for the map.
  Mapper(Pipeline pipeline, MapperOptions options);

  // Registers `scan` (sensor frame) to the map from `prior` (scanner -> world), adds it to the map. The
  // first scan is placed at `prior`. A failed registration keeps the prior and is not added to the map.
  const ScanRecord& add(const PointCloud& scan, const Eigen::Isometry3d& prior);
  // The constant-velocity prior for the next scan: the last motion repeated.
  Eigen::Isometry3d predict() const;
  // The prior from odometry: the last pose moved by the odometry's motion from scan i-1 to scan i.
  Eigen::Isometry3d predict(const Eigen::Isometry3d& odometry_previous, const Eigen::Isometry3d& odometry_current) const;

  const std::vector<ScanRecord>& records() const { return records_; }
  const LocalMap& map() const { return map_; }
  // The recorded registration of MapperOptions::trace_scan, once that scan was registered onto a map.
  const std::optional<TracedScan>& traced() const { return traced_; }

 private:
  Result align(const PointCloud& reading, const Reference& reference, const ScanRecord& r);
  PointCloud motion_compensated(const PointCloud& scan, ScanRecord& r) const;
  std::shared_ptr<const Reference> voxel_reference();  // the map searched by its voxels (MapSearch::Voxels)
  Icp icp_;
  MapperOptions options_;
  std::optional<AdaptiveGate> gate_;
  LocalMap map_;
  std::vector<ScanRecord> records_;
  std::optional<TracedScan> traced_;
};

}  // namespace robicp::mapping
