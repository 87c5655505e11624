// robicp.Cloud (PointCloud: points, normals, descriptors as numpy views), read_cloud, write_cloud.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>

#include "bindings.hpp"
#include "numpy_convert.hpp"
#include "robicp/io/io.hpp"

namespace py = pybind11;

namespace robicp::python {

namespace {
using CloudPtr = std::shared_ptr<PointCloud>;

CloudPtr make_cloud(py::object points, py::object normals, py::object descriptors) {
  auto c = std::make_shared<PointCloud>();
  c->points = to_points(points, "points");
  if (!normals.is_none()) c->normals = to_points(normals, "normals", c->size());
  if (!descriptors.is_none())
    for (const auto& [key, value] : descriptors.cast<py::dict>()) {
      const std::string name = py::str(key);
      c->set_descriptor(name, to_descriptor(value, "descriptor '" + name + "'", c->size()));
    }
  return c;
}

py::object normals_of(py::object self) {
  const PointCloud& c = self.cast<const PointCloud&>();
  return c.has_normals() ? py::object(points_view(c.normals, self)) : py::none();
}

py::dict descriptors_of(py::object self) {
  py::dict d;
  for (const auto& [name, values] : self.cast<const PointCloud&>().descriptors)
    d[py::str(name)] = descriptor_view(values, self);
  return d;
}

std::string repr(const PointCloud& c) {
  std::string s = "<robicp.Cloud " + std::to_string(c.size()) + " points";
  if (c.has_normals()) s += ", normals";
  for (const auto& [name, values] : c.descriptors) s += ", " + name;
  return s + ">";
}

CloudPtr read(const std::filesystem::path& path) {
  py::gil_scoped_release unlocked;
  return std::make_shared<PointCloud>(read_cloud(path.string()));
}

void write(const std::filesystem::path& path, const PointCloud& cloud) {
  py::gil_scoped_release unlocked;
  write_cloud(path.string(), cloud);
}
}  // namespace

void bind_cloud(py::module_& m) {
  py::class_<PointCloud, CloudPtr>(m, "Cloud", "A point cloud: float32 points, optional normals, named descriptors.")
      .def(py::init(&make_cloud), py::arg("points"), py::arg("normals") = py::none(),
           py::arg("descriptors") = py::none(),
           "Cloud(points, normals=None, descriptors=None): points and normals (N, 3), float32 or float64, C or\n"
           "Fortran order (copied to float32); descriptors a dict of (N,) or (N, d) arrays, by libpointmatcher's\n"
           "names ('intensity', 'densities', ...). ValueError on a wrong shape or dtype.")
      .def_property_readonly("points", [](py::object self) { return points_view(self.cast<const PointCloud&>().points, self); },
                             "(N, 3) float32 view of the points (no copy; writing to it changes the cloud).")
      .def_property_readonly("normals", &normals_of, "(N, 3) float32 view of the normals, or None.")
      .def_property_readonly("descriptors", &descriptors_of,
                             "dict name -> (N,) or (N, d) float32 view of each descriptor.")
      .def("__len__", &PointCloud::size)
      .def("__repr__", &repr)
      .def("copy", [](const PointCloud& c) { return std::make_shared<PointCloud>(c); }, "A deep copy.")
      .def(
          "transformed",
          [](const PointCloud& c, py::object T) {
            auto moved = std::make_shared<PointCloud>(c);
            moved->transform(to_transform(T, "T"));
            return moved;
          },
          py::arg("T"), "A copy moved by the 4x4 rigid transform T (points, normals, observation directions).");
  m.def("read_cloud", &read, py::arg("path"),
        "Reads a cloud: .ply .pcd .vtk .csv .bin (KITTI) .xyz/.txt, by extension. FileError names the file and\n"
        "the line or byte and what was expected.");
  m.def("write_cloud", &write, py::arg("path"), py::arg("cloud"),
        "Writes a cloud in the format of the extension (PLY binary, PCD binary, VTK ASCII, CSV, KITTI .bin, XYZ).");
}

}  // namespace robicp::python
