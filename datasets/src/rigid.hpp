#pragma once
// Validation of rigid transforms read from pose files.
#include <Eigen/Geometry>

namespace robicp::study::detail {

// Orthonormal with determinant +1 up to `tol`: pose files print 6-9 digits, so exactness is not expected.
inline bool is_rotation(const Eigen::Matrix3d& R, double tol = 1e-3) {
  return R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < tol &&
         R.determinant() > 0;
}

}  // namespace robicp::study::detail
