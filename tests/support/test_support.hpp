#pragma once
// Shared helpers for tests: data paths, synthetic scenes, random rigid transforms (errors: perturbation.hpp).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "robicp/cloud.hpp"
#include "robicp/datasets/perturbation.hpp"  // translation_error, rotation_error: the study's own measures

namespace robicp::test {

// Path of a file in ../shared/data (e.g. "libpointmatcher/outdoor-cloud.00000.vtk").
std::string data_path(const std::string& name);
// A temporary directory unique to this test process.
std::string temp_dir();
// A path in temp_dir() with no file there (nor SQLite's -wal/-shm companions).
std::string fresh_path(const std::string& name);

// A cloud of the given points with descriptor "id" = each point's index, to follow points through a filter.
PointCloud cloud_of(const std::vector<Eigen::Vector3f>& points);
// The "id" descriptor of cloud_of, in the cloud's order.
std::vector<int> ids_of(const PointCloud& cloud);

// A closed room (floor, ceiling, 4 walls) with a box and a pillar inside, about 8 x 6 x 3 m, `n` points
// sampled uniformly on its surfaces, exact normals, seeded. Well constrained for point-to-plane.
PointCloud make_room(int n, std::uint64_t seed);
// Adds Gaussian noise of std `sigma` (m) to every coordinate.
void add_noise(PointCloud& cloud, double sigma, std::uint64_t seed);
// Rigid transform: translation uniform in a ball of radius `max_translation`, rotation uniform in
// [0, max_angle_deg] about a uniformly random axis (the paper's perturbation).
Eigen::Isometry3d random_transform(std::uint64_t seed, double max_translation, double max_angle_deg);

}  // namespace robicp::test
