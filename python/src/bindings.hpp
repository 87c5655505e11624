#pragma once
// The Python module robicp._robicp: each topic binds its part.
#include <pybind11/pybind11.h>

namespace robicp::python {

void bind_errors(pybind11::module_& m);    // robicp.Error, FileError, ConfigError
void bind_cloud(pybind11::module_& m);     // Cloud, read_cloud, write_cloud
void bind_pipeline(pybind11::module_& m);  // Pipeline, Reference, Result, paper names
void bind_perturbation(pybind11::module_& m);  // random_perturbation, transform_errors

}  // namespace robicp::python
