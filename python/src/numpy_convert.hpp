#pragma once
// numpy <-> Eigen: views where the memory layout allows, copies with a ValueError saying what was expected
// otherwise.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Geometry>
#include <string>

#include "robicp/cloud.hpp"

namespace robicp::python {

// A 3 x N column-major matrix seen as an N x 3 C-ordered float32 array (no copy), alive while `owner` is.
pybind11::array points_view(const Matrix3Xf& m, pybind11::handle owner);
// A d x N descriptor seen as N x d (or N for d = 1), no copy.
pybind11::array descriptor_view(const Eigen::MatrixXf& m, pybind11::handle owner);

// An (N, 3) float32 or float64 array of any order (or a nested sequence of floats) as 3 x N floats.
// `rows`, if >= 0, is the N it must have. Raises ValueError naming `what`.
Matrix3Xf to_points(pybind11::handle array, const std::string& what, Index rows = -1);
// An (N,) or (N, d) float array as d x N.
Eigen::MatrixXf to_descriptor(pybind11::handle array, const std::string& what, Index rows);
// A 4 x 4 rigid transform (float array); None gives the identity.
Eigen::Isometry3d to_transform(pybind11::handle matrix, const std::string& what);
pybind11::array_t<double> to_numpy(const Eigen::MatrixXd& m);  // a copy, C order

}  // namespace robicp::python
