#pragma once
// A spinning multi-beam lidar: `beams` rings evenly spread over a vertical field of view, each
// sampled `azimuth_steps` times per turn. First return only (occlusion), Gaussian range noise,
// optional dropouts. Points come out in the sensor frame (x forward, y left, z up).
//
// The default samples about 1 x 1 degree over -60..+75 degrees of elevation, ~46k rays: nearly the
// sphere that ETH's rotating Hokuyo covers, and isotropic enough that a point's 20 nearest
// neighbours span several rings (a 32-ring lidar's neighbours lie on one ring: degenerate normals).
#include <Eigen/Geometry>
#include <cstdint>

#include "robicp/cloud.hpp"
#include "robicp/datasets/sim/scene.hpp"

namespace robicp::study::sim {

struct LidarOptions {
  int beams = 128;                   // vertical rings
  double elevation_min_deg = -60;    // lowest ring
  double elevation_max_deg = 75;     // highest ring
  int azimuth_steps = 360;           // horizontal resolution: samples per turn
  double min_range = 0.3;            // returns closer than this are discarded (the robot itself)
  double max_range = 30;             // like the Hokuyo UTM-30LX of the ETH datasets
  double range_noise = 0.01;         // sigma of the range noise (m); truncated at 4 sigma
  double dropout = 0;                // probability that a return is lost
  bool normals = false;              // attach the exact surface normals (sensor frame)
};

// Throws robicp::Error if an option is out of range.
void validate(const LidarOptions& options);

// Unit ray directions in the sensor frame, ring by ring; `azimuth_offset` (rad) turns the pattern.
Matrix3Xf ray_directions(const LidarOptions& options, double azimuth_offset = 0);

// One scan from `pose` (sensor -> world). The noise, dropouts and the starting azimuth of the turn
// come from `seed` only, so the same (scene, pose, options, seed) always gives the same cloud.
PointCloud scan(const Scene& scene, const Eigen::Isometry3d& pose, const LidarOptions& options, std::uint64_t seed);

// Fraction of `points_world` (every `stride`-th one) that a scanner at `pose` would see: within its
// ranges and elevations, and not hidden behind a surface closer than the point by more than `tolerance`.
// The simulator's ground-truth overlap of two scans' fields of view.
double visible_fraction(const Scene& scene, const Eigen::Isometry3d& pose, const LidarOptions& options,
                        const Matrix3Xf& points_world, int stride = 1, double tolerance = 0.25);

}  // namespace robicp::study::sim
