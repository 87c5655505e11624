#pragma once
// The point-to-plane normal equations of one iteration, accumulated in one pass over the pairs.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robicp/minimizers/error_minimizer.hpp"

namespace robicp {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// min_x sum_m w_m (J_m . x - d_m)^2 with x = (omega, t), J_m = [p_m x n_m ; n_m], d_m = n_m . (q_m - p_m):
// the small-angle linearisation of sum w (n . (R p + t - q))^2 (Chen & Medioni 1992; paper Eq. 3).
struct PointToPlaneSystem {
  Matrix6d A = Matrix6d::Zero();  // sum w J J^T (symmetric, both triangles filled)
  Vector6d b = Vector6d::Zero();  // sum w J d
  double weight_sum = 0;          // sum w
  Eigen::Vector3d point_sum = Eigen::Vector3d::Zero();  // sum w p (weighted centroid * weight_sum)
  double point_norm2_sum = 0;     // sum w |p|^2 (for the RMS radius)
  long positive = 0;              // pairs with w > 0

  Eigen::Vector3d centroid() const;  // weighted centroid of the reading points
  double rms_radius() const;         // weighted RMS distance of the reading points from the centroid
};

// Which kernel runs: Auto picks AVX2+FMA (4 pairs per step) when the CPU has it, else the baseline
// (2 pairs per step, SSE2 on x86-64). Baseline is selectable so tests cover it on any machine.
enum class AccumulateKernel { Auto, Baseline };

// One pass, no allocation, double accumulation. `planar`: the normals' z component is taken as 0
// (libpointmatcher's force2D residual). Requires pairs.reference_normals; throws robicp::Error on
// inconsistent counts or an out-of-range id (checked before any point is read).
PointToPlaneSystem accumulate_point_to_plane(const MatchedPairs& pairs, bool planar,
                                             AccumulateKernel kernel = AccumulateKernel::Auto);

// Rigid delta from (omega, t) about `centre`: p -> centre + exp([omega]x) (p - centre) + t, with the
// axis-angle exponential; its first-order expansion is the linearised step p + omega x (p - centre) + t.
Eigen::Isometry3d twist_to_delta(const Vector6d& x, const Eigen::Vector3d& centre);

}  // namespace robicp
