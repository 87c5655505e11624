// robicp's errors as Python exceptions with the same messages: Error(RuntimeError), FileError(Error, OSError)
// with .file and .where, ConfigError(Error, ValueError).
#include "bindings.hpp"
#include "robicp/error.hpp"

namespace py = pybind11;

namespace robicp::python {

namespace {
// The exception types, created once at import (a translator is a plain function: it cannot capture them).
PyObject* error_type = nullptr;
PyObject* file_error_type = nullptr;
PyObject* config_error_type = nullptr;

PyObject* new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("robicp.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

void raise_file_error(PyObject* type, const FileError& e) {
  py::object exc = py::reinterpret_borrow<py::object>(type)(e.what());
  exc.attr("file") = e.file;
  exc.attr("where") = e.where;
  PyErr_SetObject(type, exc.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const FileError& e) {
    raise_file_error(file_error_type, e);
  } catch (const ConfigError& e) {
    PyErr_SetString(config_error_type, e.what());
  } catch (const Error& e) {
    PyErr_SetString(error_type, e.what());
  }
}
}  // namespace

void bind_errors(py::module_& m) {
  error_type = new_exception(m, "Error", "Base of every error robicp raises.",
                             py::make_tuple(py::handle(PyExc_RuntimeError)));
  file_error_type = new_exception(
      m, "FileError", "A malformed, truncated or unreadable file; .file and .where (\"line 12\", \"byte 4096\").",
      py::make_tuple(py::handle(error_type), py::handle(PyExc_OSError)));
  config_error_type = new_exception(
      m, "ConfigError", "An unknown module or parameter, or a value out of range, in a configuration.",
      py::make_tuple(py::handle(error_type), py::handle(PyExc_ValueError)));
  py::register_exception_translator(&translate);
}

}  // namespace robicp::python
