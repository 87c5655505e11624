#include "pca.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

namespace robicp {

namespace {
// Rank < 2 test as libpointmatcher's FullPivHouseholderQR rank (threshold 3 * float epsilon, relative).
bool rank_below_two(const Eigen::Vector3d& ascending) {
  return !(ascending[1] > 3.0 * std::numeric_limits<float>::epsilon() * ascending[2]);
}
}  // namespace

// Double: computeDirect is closed form, float loses small eigenvalues.
void decompose(const Eigen::Matrix3f& cov, Pca& out) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov.cast<double>());
  out.degenerate = rank_below_two(solver.eigenvalues());
  if (out.degenerate) return;  // libpointmatcher leaves eigenvalues, eigenvectors and normal at zero
  out.values = solver.eigenvalues().cast<float>();
  out.vectors = solver.eigenvectors().cast<float>();
}

// With 0 <= l0 <= l1 <= l2, c2 = l0 l1 + l0 l2 + l1 l2 <= 3 l1 l2 and l2 <= tr, so c2 > 9 eps tr^2 gives
// l1 > 3 eps l2 (rank_below_two is false); 18 eps leaves a margin far above the rounding of c2 and of the double
// eigenvalues (~1e-16 tr).
bool surely_rank_two(const Eigen::Matrix3f& covf) {
  const Eigen::Matrix3d c = covf.cast<double>();
  const double tr = c.trace();
  const double c2 = (c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0)) + (c(0, 0) * c(2, 2) - c(0, 2) * c(2, 0)) +
                    (c(1, 1) * c(2, 2) - c(1, 2) * c(2, 1));
  return c2 > 18.0 * std::numeric_limits<float>::epsilon() * tr * tr;
}

std::vector<ParamSpec> pca_switch_params(const std::string& densities_doc) {
  return {bool_param("keepNormals", true, "add the normals"),
          bool_param("keepDensities", false, "add 'densities': " + densities_doc),
          bool_param("keepEigenValues", false, "add 'eigValues' (3, ascending)"),
          bool_param("keepEigenVectors", false, "add 'eigVectors' (9, column after column)")};
}

}  // namespace robicp
