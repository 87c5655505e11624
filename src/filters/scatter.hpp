#pragma once
// Shape of a group of points: mean, scatter matrix and its eigen-decomposition, as the Elipsoids and Gestalt
// filters describe a box or a neighbourhood (libpointmatcher: covariance left unnormalised, rank >= 2 needed).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "robicp/cloud.hpp"

namespace robicp {

struct Scatter {
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  Eigen::Matrix3f matrix = Eigen::Matrix3f::Zero();   // sum of (p - mean)(p - mean)^T over the points
  float radius = 0;                                   // distance of the farthest point from the mean
  Eigen::Vector3f values = Eigen::Vector3f::Zero();   // eigenvalues of `matrix`, ascending
  Eigen::Matrix3f vectors = Eigen::Matrix3f::Zero();  // their eigenvectors (columns)
  int count = 0;

  Eigen::Vector3f normal() const { return vectors.col(0); }
  // Neighbours per m^3 of the sphere reaching the farthest point (libpointmatcher's computeDensity).
  float density() const { return static_cast<float>(count / (4.0 / 3.0 * M_PI * std::pow(double(radius), 3))); }
};

// Mean, scatter and radius of the points ids[0, n), n > 0, taken relative to the first one so that float keeps
// its precision far from the origin.
inline Scatter scatter_of(const Matrix3Xf& pts, const int* ids, int n) {
  Scatter s;
  s.count = n;
  const Eigen::Vector3f origin = pts.col(ids[0]);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int j = 0; j < n; ++j) sum += pts.col(ids[j]) - origin;
  const Eigen::Vector3f offset = sum / static_cast<float>(n);
  float r2 = 0;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3f e = pts.col(ids[j]) - origin - offset;
    s.matrix.noalias() += e * e.transpose();
    r2 = std::max(r2, e.squaredNorm());
  }
  s.mean = origin + offset;
  s.radius = std::sqrt(r2);
  return s;
}

// Fills values and vectors; false if the scatter has rank < 2 (libpointmatcher's QR rank test, relative
// threshold 3 float epsilons), which leaves no plane to describe.
inline bool decompose_scatter(Scatter& s) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(s.matrix.cast<double>());
  const Eigen::Vector3d v = solver.eigenvalues();
  if (!(v[1] > 3.0 * std::numeric_limits<float>::epsilon() * v[2])) return false;
  s.values = v.cast<float>();
  s.vectors = solver.eigenvectors().cast<float>();
  return true;
}

// A 3x3 matrix as a 9-vector, column after column (libpointmatcher's eigVectors and covariance layout).
inline Eigen::Matrix<float, 9, 1> flat(const Eigen::Matrix3f& m) {
  return Eigen::Map<const Eigen::Matrix<float, 9, 1>>(m.data());
}

}  // namespace robicp
