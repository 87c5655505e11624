#include "numpy_convert.hpp"

#include <cmath>

#include "robicp/util/transform_file.hpp"

namespace py = pybind11;

namespace robicp::python {

namespace {
std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// The array, or ValueError if `obj` is not a float32 / float64 array or sequence of numbers.
py::array float_array(py::handle obj, const std::string& what, const std::string& expected) {
  py::array a = py::array::ensure(obj);
  if (!a) throw py::value_error(what + " must be " + expected + " of float32 or float64");
  const py::dtype dt = a.dtype();
  if (dt.kind() != 'f' || (dt.itemsize() != 4 && dt.itemsize() != 8))
    throw py::value_error(what + " must be " + expected + " of float32 or float64; got dtype " +
                          dt.attr("name").cast<std::string>());
  return a;
}

// Copies a 2-D array of any strides into the column-major d x N matrix `out` (rows of `a` are columns of out).
template <class Scalar, class Matrix>
void copy_transposed(const py::array& a, Matrix& out) {
  const auto v = a.unchecked<Scalar, 2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    for (py::ssize_t j = 0; j < v.shape(1); ++j) out(j, i) = static_cast<float>(v(i, j));
}

template <class Matrix>
void copy_any(const py::array& a, Matrix& out) {
  if (a.dtype().itemsize() == 4) return copy_transposed<float>(a, out);
  copy_transposed<double>(a, out);
}
}  // namespace

py::array points_view(const Matrix3Xf& m, py::handle owner) {
  return py::array_t<float>({m.cols(), Index{3}}, {3 * sizeof(float), sizeof(float)}, m.data(), owner);
}

py::array descriptor_view(const Eigen::MatrixXf& m, py::handle owner) {
  if (m.rows() == 1) return py::array_t<float>({m.cols()}, {sizeof(float)}, m.data(), owner);
  const auto d = static_cast<py::ssize_t>(m.rows());
  return py::array_t<float>({static_cast<py::ssize_t>(m.cols()), d},
                            {d * static_cast<py::ssize_t>(sizeof(float)), static_cast<py::ssize_t>(sizeof(float))},
                            m.data(), owner);
}

Matrix3Xf to_points(py::handle obj, const std::string& what, Index rows) {
  const std::string expected = rows < 0 ? "an (N, 3) array" : "an (" + std::to_string(rows) + ", 3) array";
  const py::array a = float_array(obj, what, expected);
  if (a.ndim() != 2 || a.shape(1) != 3 || (rows >= 0 && a.shape(0) != rows))
    throw py::value_error(what + " must be " + expected + "; got shape " + shape_text(a));
  Matrix3Xf m(3, a.shape(0));
  copy_any(a, m);
  return m;
}

Eigen::MatrixXf to_descriptor(py::handle obj, const std::string& what, Index rows) {
  const std::string expected = "an (" + std::to_string(rows) + ",) or (" + std::to_string(rows) + ", d) array";
  py::array a = float_array(obj, what, expected);
  if (a.ndim() == 1) a = a.attr("reshape")(-1, 1);
  if (a.ndim() != 2 || a.shape(0) != rows || a.shape(1) < 1)
    throw py::value_error(what + " must be " + expected + "; got shape " + shape_text(a));
  Eigen::MatrixXf m(a.shape(1), rows);
  copy_any(a, m);
  return m;
}

Eigen::Isometry3d to_transform(py::handle obj, const std::string& what) {
  if (obj.is_none()) return Eigen::Isometry3d::Identity();
  const py::array a = py::array::ensure(obj);  // any numbers: an integer identity is a transform too
  if (!a || !(a.dtype().kind() == 'f' || a.dtype().kind() == 'i' || a.dtype().kind() == 'u'))
    throw py::value_error(what + " must be a (4, 4) array of numbers");
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(what + " must be a (4, 4) array; got shape " + shape_text(a));
  const py::array_t<double, py::array::forcecast> d(a);
  const auto v = d.unchecked<2>();
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) M(i, j) = v(i, j);
  const std::optional<Eigen::Isometry3d> T = rigid_transform(M);  // as the CLI reads --initial
  if (!T) throw py::value_error(what + " must be a rigid transform [R t; 0 0 0 1] with R a rotation (within 1e-4)");
  return *T;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto v = a.mutable_unchecked<2>();
  for (Index i = 0; i < m.rows(); ++i)
    for (Index j = 0; j < m.cols(); ++j) v(i, j) = m(i, j);
  return a;
}

}  // namespace robicp::python
