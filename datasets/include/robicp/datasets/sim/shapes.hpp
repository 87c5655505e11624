#pragma once
// Compound shapes made of primitives, shared by the environments: blocks, walls with doorways,
// benches.
#include <vector>

#include "robicp/datasets/sim/scene.hpp"

namespace robicp::study::sim {

Eigen::Matrix3d yaw_rotation(double yaw);

// A box of `size` (length along its yaw direction, width, height) standing with its bottom centre at `foot`.
void add_block(Scene& scene, const Vec3& foot, const Vec3& size, double yaw = 0);

// A gap in a wall, `from`..`to` metres along it from its start, open up to `top` (a lintel above).
struct Opening {
  double from, to, top;
};
// A straight wall from a to b (plan view), between heights z0 and z1, with doorways or windows.
void add_wall(Scene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z0, double z1,
              double thickness, std::vector<Opening> openings = {});

// A park bench (seat, backrest, two leg frames) with its seat front facing `yaw` + 90 degrees.
void add_bench(Scene& scene, const Vec3& foot, double yaw);

}  // namespace robicp::study::sim
