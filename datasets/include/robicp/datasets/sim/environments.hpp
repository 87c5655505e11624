#pragma once
// The three environment types of the paper, generated from a seed, each with a walk of scanner
// poses through it (like the ~35 scans of each ETH sequence).
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <vector>

#include "robicp/datasets/dataset.hpp"
#include "robicp/datasets/sim/scene.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study::sim {

struct World {
  Scene scene;                          // built, ready to cast
  std::vector<Eigen::Isometry3d> path;  // scanner -> world, in walking order
};

// Structured: a building interior with a pillared hall, a ring of corridors, doors and rooms (~Hauptgebaude).
World make_building(std::uint64_t seed, int scans);
// Semi-structured: a park with a gazebo, benches, lamp posts, sparse trees and a building corner (~Gazebo Summer).
World make_park(std::uint64_t seed, int scans);
// Unstructured: a forest of dense trunks with branches and foliage on uneven ground (~Wood Summer).
World make_forest(std::uint64_t seed, int scans);
// The indoor-outdoor route of the paper's mapping test: a corridor opening onto a park, a loop through
// it and back, start and end at the same place (~160 m). `scans` poses evenly spaced along it.
World make_route(std::uint64_t seed, int scans);
// Dispatches on the type; throws robicp::Error for Environment::Unknown or scans < 1.
World make_world(Environment environment, std::uint64_t seed, int scans);

// Driven sequences: the same environments (their scenes kept clear of the drive too, so they differ from the
// walk's), a robot driving a smooth closed course through them with poses `spacing` m apart.
// The building: twice round the ring of corridors, then across the hall and round the north half.
World drive_building(std::uint64_t seed, double spacing);
// The park: a figure eight of 14 m circles through the gazebo, three circles (north, south, north).
World drive_park(std::uint64_t seed, double spacing);
// The forest: the same figure eight through the trees.
World drive_forest(std::uint64_t seed, double spacing);
// Dispatches on the type; throws robicp::Error for Environment::Unknown.
World make_drive(Environment environment, std::uint64_t seed, double spacing = 0.5);

// The polyline with each interior corner replaced by a circular arc of `radius` tangent to both sides,
// sampled about every `step` m (a robot turns gradually). The sides must be longer than the arcs' cuts.
std::vector<Eigen::Vector2d> round_corners(const std::vector<Eigen::Vector2d>& waypoints, double radius, double step = 0.1);
// `circles` circles of `radius` alternately north (counter-clockwise) and south (clockwise) of `centre`,
// starting and ending there heading +x: a closed, smooth figure eight.
std::vector<Eigen::Vector2d> figure_eight(const Eigen::Vector2d& centre, double radius, int circles, double step = 0.1);
// Scanner poses about `spacing` m apart along `drive`, `height` above `ground`, facing along it with 0.02 rad of
// yaw and 0.01 rad of tilt jitter.
std::vector<Eigen::Isometry3d> drive_poses(const std::vector<Eigen::Vector2d>& drive, double spacing, double height,
                                           const std::function<double(double, double)>& ground, Rng& rng);
// Distance in plan view from p to the nearer of the walk and the drive (empty for the walk's own world).
double clearance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& walk_path,
                 const std::vector<Eigen::Vector2d>& drive);

// `n` poses evenly spaced by arc length along the plan-view polyline `waypoints`, `height` above
// `ground(x, y)`, facing along the walk give or take `yaw_jitter` (rad), tilted by up to `tilt` (rad)
// about a random horizontal axis (a tripod or robot on uneven ground).
std::vector<Eigen::Isometry3d> walk(const std::vector<Eigen::Vector2d>& waypoints, int n, double height,
                                    const std::function<double(double, double)>& ground, double yaw_jitter,
                                    double tilt, Rng& rng);

// A uniform random point of the plan-view rectangle [x0, x1] x [y0, y1], x drawn first. (Never pass two
// rng draws as arguments of one call: their order is unspecified, and worlds would differ by compiler.)
Eigen::Vector2d uniform_point(Rng& rng, double x0, double x1, double y0, double y1);
// n ground undulations: wavelength uniform in [min_wavelength, max_wavelength] m, random direction and phase,
// amplitude uniform in [min_amplitude, max_amplitude] m.
std::vector<HeightField::Wave> random_waves(Rng& rng, int n, double min_wavelength, double max_wavelength,
                                            double min_amplitude, double max_amplitude);

// Distance in plan view from p to the polyline (to keep trees and furniture off the walk).
double distance_to_path(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& waypoints);

}  // namespace robicp::study::sim
