// The paper's perturbed starts and error metrics (Experiments section), as the study draws and measures them.
#include "bindings.hpp"
#include "numpy_convert.hpp"
#include "robicp/datasets/perturbation.hpp"

namespace py = pybind11;

namespace robicp::python {

void bind_perturbation(py::module_& m) {
  m.def(
      "random_perturbation",
      [](std::uint64_t seed, double max_translation, double max_angle_deg) {
        return to_numpy(random_perturbation(seed, max_translation, max_angle_deg).matrix());
      },
      py::arg("seed"), py::arg("max_translation") = 1.0, py::arg("max_angle_deg") = 25.0,
      "A 4x4 rigid perturbation as the study draws them: translation uniform in a ball of radius\n"
      "max_translation (m), rotation angle uniform in [0, max_angle_deg] about a uniformly random axis.");
  m.def(
      "transform_errors",
      [](py::object a, py::object b) {
        const Eigen::Isometry3d A = to_transform(a, "a"), B = to_transform(b, "b");
        return py::make_tuple(translation_error(A, B), rotation_error(A, B));
      },
      py::arg("a"), py::arg("b"),
      "(translation m, rotation rad) of Delta = a^-1 b: |Delta_t| and arccos((tr(Delta_R) - 1) / 2), the\n"
      "paper's error metrics (as the study's dt and dtheta).");
}

}  // namespace robicp::python
