// robicp._robicp: the C++ library as a Python extension (re-exported by the package robicp).
#include "bindings.hpp"

PYBIND11_MODULE(_robicp, m) {
  m.doc() = "robicp: robust ICP point cloud registration (the C++ core; use the package `robicp`).";
  robicp::python::bind_errors(m);
  robicp::python::bind_cloud(m);
  robicp::python::bind_pipeline(m);
  robicp::python::bind_perturbation(m);
  m.attr("__version__") = ROBICP_VERSION;
}
