// robicp.Pipeline (an Icp), robicp.Reference (a prepared reference) and robicp.Result.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "bindings.hpp"
#include "numpy_convert.hpp"
#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/pipeline/presets.hpp"
#include "robicp/pipeline/trace.hpp"

namespace py = pybind11;

namespace robicp::python {

namespace {
using IcpPtr = std::shared_ptr<const Icp>;
struct PreparedReference {
  std::shared_ptr<const Reference> ref;
};
// A Result and, if asked, the last iteration's pairs with their weights and the filtered reading.
struct Registered {
  Result result;
  bool has_pairs = false;
  std::vector<int> reading_ids, reference_ids;
  Eigen::ArrayXf weights;
  std::shared_ptr<PointCloud> reading;
  std::shared_ptr<RegistrationTrace> trace;  // iterations=True: every iteration
};

// Text with a newline or a colon that is not an existing file is YAML; anything else a path.
IcpPtr from_yaml(py::object source) {
  if (py::isinstance<py::str>(source)) {
    const std::string s = source.cast<std::string>();
    const bool text = s.find('\n') != std::string::npos || (s.find(':') != std::string::npos && !std::filesystem::exists(s));
    if (text) return std::make_shared<Icp>(parse_pipeline(s, "<yaml text>"));
  }
  const std::filesystem::path path = source.cast<std::filesystem::path>();
  return std::make_shared<Icp>(load_pipeline(path.string()));
}

IcpPtr paper(const std::string& filter, py::object parameter, py::object base) {
  const double p = parameter.is_none() ? std::numeric_limits<double>::quiet_NaN() : parameter.cast<double>();
  Pipeline start = base.is_none() ? default_pipeline() : base.cast<const Icp&>().pipeline();
  return std::make_shared<Icp>(paper_pipeline(std::move(start), filter, p));
}

py::dict modules_of(const Icp& icp) {
  const Pipeline& p = icp.pipeline();
  auto names = [](const auto& stage) {
    py::list l;
    for (const auto& m : stage) l.append(m->name());
    return l;
  };
  py::dict d;
  d["readingDataPointsFilters"] = names(p.reading_filters);
  d["referenceDataPointsFilters"] = names(p.reference_filters);
  d["outlierFilters"] = names(p.outlier_filters);
  d["errorMinimizer"] = p.minimizer->name();
  d["transformationCheckers"] = names(p.checkers);
  return d;
}

PreparedReference prepare(const Icp& icp, std::shared_ptr<PointCloud> cloud, std::uint64_t seed) {
  py::gil_scoped_release unlocked;
  return {icp.prepare_reference(*cloud, Icp::reference_seed(seed))};
}

// The observer that keeps the last iteration's pairs, weights and filtered reading in `out`.
IterationObserver keep_last_iteration(Registered& out) {
  return [&out](const IterationView& v) {
    out.has_pairs = true;
    out.reading_ids = *v.reading_ids;
    out.reference_ids = *v.reference_ids;
    out.weights = *v.weights;
    if (!out.reading) out.reading = std::make_shared<PointCloud>(*v.reading);
  };
}

// What register and align watch: the last iteration (weights=True) and every one (iterations=True).
IterationObserver watch(Registered& out, bool weights, bool iterations) {
  if (iterations) out.trace = std::make_shared<RegistrationTrace>();
  IterationObserver keep = weights ? keep_last_iteration(out) : nullptr;
  IterationObserver record = iterations ? out.trace->observer() : nullptr;
  return [keep, record](const IterationView& v) {
    if (keep) keep(v);
    if (record) record(v);
  };
}

// The registration of `reading` on `reference` (a Cloud, or a Reference prepared by any pipeline), as the CLI's.
Registered register_pair(const Icp& icp, py::object reference, std::shared_ptr<PointCloud> reading, py::object initial,
                         std::uint64_t seed, bool weights, bool iterations) {
  const Eigen::Isometry3d T0 = to_transform(initial, "initial");
  std::shared_ptr<const Reference> ref;
  std::shared_ptr<PointCloud> cloud;
  if (py::isinstance<PreparedReference>(reference)) ref = reference.cast<const PreparedReference&>().ref;
  else if (py::isinstance<PointCloud>(reference)) cloud = reference.cast<std::shared_ptr<PointCloud>>();
  else throw py::type_error("reference must be a robicp.Cloud or a robicp.Reference");
  Registered out;
  const IterationObserver observer = watch(out, weights, iterations);
  py::gil_scoped_release unlocked;
  if (cloud) ref = icp.prepare_reference(*cloud, Icp::reference_seed(seed));
  out.result = icp.register_reading(*reading, *ref, T0, seed, weights || iterations ? &observer : nullptr);
  if (cloud) {  // as Icp::operator()
    out.result.times.filter_reference = ref->filter_seconds;
    out.result.times.kdtree = ref->kdtree_seconds;
    out.result.times.total += ref->filter_seconds + ref->kdtree_seconds;
  }
  return out;
}

std::shared_ptr<PointCloud> filter_reading(const Icp& icp, std::shared_ptr<PointCloud> reading, std::uint64_t seed) {
  py::gil_scoped_release unlocked;
  return std::make_shared<PointCloud>(icp.filter_reading(*reading, Icp::reading_seed(seed)));
}

Registered align(const Icp& icp, std::shared_ptr<PointCloud> filtered, const PreparedReference& reference,
                 py::object initial, bool weights, bool iterations) {
  const Eigen::Isometry3d T0 = to_transform(initial, "initial");
  Registered out;
  const IterationObserver observer = watch(out, weights, iterations);
  py::gil_scoped_release unlocked;
  out.result = icp.align(*filtered, *reference.ref, T0, nullptr, weights || iterations ? &observer : nullptr);
  return out;
}

py::dict times_of(const StageTimes& t) {
  py::dict d;
  d["filter_reading"] = t.filter_reading;
  d["filter_reference"] = t.filter_reference;
  d["kdtree"] = t.kdtree;
  d["matching"] = t.matching;
  d["outliers"] = t.outliers;
  d["minimization"] = t.minimization;
  d["checking"] = t.checking;
  d["total"] = t.total;
  return d;
}

py::array_t<std::int32_t> pairs_array(const std::vector<int>& reading_ids, const std::vector<int>& reference_ids) {
  py::array_t<std::int32_t> ids({static_cast<py::ssize_t>(reading_ids.size()), py::ssize_t{2}});
  auto v = ids.mutable_unchecked<2>();
  for (size_t j = 0; j < reading_ids.size(); ++j) {
    v(j, 0) = reading_ids[j];
    v(j, 1) = reference_ids[j];
  }
  return ids;
}

py::object pairs_of(const Registered& r) {
  if (!r.has_pairs) return py::none();
  return pairs_array(r.reading_ids, r.reference_ids);
}

py::object weights_of(const Registered& r) {
  if (!r.has_pairs) return py::none();
  return py::array_t<float>(r.weights.size(), r.weights.data());
}

// iterations=True: per iteration (transform [scale R | t] after it, weights (M,), pairs (M, 2)).
py::object iterations_of(const Registered& r) {
  if (!r.trace) return py::none();
  py::list out;
  for (const IterationRecord& it : r.trace->iterations()) {
    Eigen::Matrix4d m = it.transform.matrix();
    m.topLeftCorner<3, 3>() *= it.scale;
    out.append(py::make_tuple(to_numpy(m), py::array_t<float>(it.weights.size(), it.weights.data()),
                              pairs_array(it.reading_ids, it.reference_ids)));
  }
  return std::move(out);
}

std::string result_repr(const Registered& r) {
  return "<robicp.Result " + std::string(to_string(r.result.status)) + " after " +
         std::to_string(r.result.iterations) + " iterations, inlier ratio " +
         std::to_string(r.result.inlier_ratio).substr(0, 5) + ">";
}

void bind_result(py::module_& m) {
  py::class_<Registered>(m, "Result", "One registration's outcome (reading -> reference).")
      .def_property_readonly("transform", [](const Registered& r) { return to_numpy(r.result.matrix()); },
                             "4x4 map of reading points onto the reference ([scale R | t]; rigid unless a\n"
                             "similarity minimizer was used).")
      .def_property_readonly("scale", [](const Registered& r) { return r.result.scale; })
      .def_property_readonly("status", [](const Registered& r) { return std::string(to_string(r.result.status)); },
                             "'converged', 'max-iterations' or 'failed'.")
      .def_property_readonly("ok", [](const Registered& r) { return r.result.ok(); }, "status != 'failed'.")
      .def_property_readonly("message", [](const Registered& r) { return r.result.message; },
                             "Why it stopped or failed, or what was under-constrained.")
      .def_property_readonly("iterations", [](const Registered& r) { return r.result.iterations; })
      .def_property_readonly("degenerate", [](const Registered& r) { return r.result.degenerate; },
                             "The minimizer found an unobservable direction (plane, corridor).")
      .def_property_readonly("inlier_ratio", [](const Registered& r) { return r.result.inlier_ratio; },
                             "Matches with weight > 0 / matches, last iteration.")
      .def_property_readonly("reading_points", [](const Registered& r) { return r.result.reading_points; })
      .def_property_readonly("reference_points", [](const Registered& r) { return r.result.reference_points; })
      .def_property_readonly("covariance",
                             [](const Registered& r) {
                               return r.result.covariance ? py::object(to_numpy(*r.result.covariance)) : py::none();
                             },
                             "6x6 covariance (rx ry rz, tx ty tz) of the *WithCov minimizers, else None.")
      .def_property_readonly("times", [](const Registered& r) { return times_of(r.result.times); },
                             "Seconds per stage: filter_reading, filter_reference, kdtree, matching, outliers,\n"
                             "minimization, checking, total.")
      .def_property_readonly("weights", &weights_of,
                             "register(..., weights=True): the last iteration's weight per pair (M,), else None.")
      .def_property_readonly("pairs", &pairs_of,
                             "register(..., weights=True): (M, 2) int32, each pair's point in .reading and in the\n"
                             "reference's filtered cloud (Reference.cloud), else None.")
      .def_property_readonly("reading",
                             [](const Registered& r) {
                               if (!r.reading && r.trace && !r.trace->iterations().empty())
                                 return std::make_shared<PointCloud>(r.trace->reading());
                               return r.reading;
                             },
                             "register(..., weights=True or iterations=True): the filtered reading, in its own\n"
                             "frame, else None.")
      .def_property_readonly("iterations_trace", &iterations_of,
                             "register(..., iterations=True): per ICP iteration a tuple (transform (4, 4) after it,\n"
                             "weights (M,) float32, pairs (M, 2) int32 as in .pairs), else None.")
      .def("__repr__", &result_repr);
}

Eigen::Matrix3Xf uncentred_points(const Reference& r) {
  Eigen::Matrix3Xf p = r.cloud.points;
  p.colwise() += r.origin.cast<float>();
  return p;
}

void bind_reference(py::module_& m) {
  py::class_<PreparedReference>(m, "Reference",
                                "A filtered reference with its kd-tree (Pipeline.prepare_reference): reuse it across\n"
                                "registrations and threads.")
      .def_property_readonly("cloud",
                             [](const PreparedReference& r) {
                               auto c = std::make_shared<PointCloud>(r.ref->cloud);
                               c->points = uncentred_points(*r.ref);
                               return c;
                             },
                             "The filtered reference (a copy), in its own frame; Result.pairs index it.")
      .def("__len__", [](const PreparedReference& r) { return r.ref->cloud.size(); })
      .def_property_readonly("filter_seconds", [](const PreparedReference& r) { return r.ref->filter_seconds; })
      .def_property_readonly("kdtree_seconds", [](const PreparedReference& r) { return r.ref->kdtree_seconds; });
}

void bind_icp(py::module_& m) {
  py::class_<Icp, std::shared_ptr<Icp>>(m, "Pipeline",
                                        "An ICP pipeline: data filters, kd-tree matching, outlier filters, error\n"
                                        "minimizer, transformation checkers (libpointmatcher's YAML names).\n"
                                        "Immutable: one Pipeline may register in any number of threads at once.")
      .def_static("from_yaml", &from_yaml, py::arg("source"),
                  "A pipeline from a YAML file path, or from YAML text (a string with a newline or a colon).\n"
                  "ConfigError names the source, line, module and parameter and lists what is valid.")
      .def_static("default", [] { return std::make_shared<Icp>(default_pipeline()); },
                  "The paper's Table II pipeline with Cauchy MAD (k = 0.8): the CLI's default.")
      .def_static("paper", &paper, py::arg("filter"), py::arg("parameter") = py::none(), py::arg("base") = py::none(),
                  "Table II's pipeline (or `base`'s) with the outlier filter of Table III named `filter` ('L2', 'L1',\n"
                  "'Huber MAD', 'Cauchy', 'Cauchy MAD', 'Cauchy Berg', 'SC MAD', 'GM MAD', 'Welsch MAD', 'Tukey MAD',\n"
                  "'Student', 'Max. Dist.', 'Trim', 'Var. Trim.') at `parameter` (None: Table III's 'All' value).")
      .def_property("threads", &Icp::threads, &Icp::set_threads,
                    "Threads of one registration (default 1; 0: every core): both clouds' filters at once and the\n"
                    "kNN in chunks; the same result for any count. Set it before registering, not while.")
      .def_property_readonly("modules", &modules_of, "Module names per stage, by libpointmatcher's YAML keys.")
      .def("prepare_reference", &prepare, py::arg("reference"), py::arg("seed") = 1,
           "Filters the reference and builds its kd-tree once, for many registrations (the GIL is released).")
      .def("register", &register_pair, py::arg("reference"), py::arg("reading"), py::arg("initial") = py::none(),
           py::kw_only(), py::arg("seed") = 1, py::arg("weights") = false, py::arg("iterations") = false,
           "Registers `reading` onto `reference` (a Cloud or a Reference) from `initial` (4x4, reading ->\n"
           "reference; None: identity). `seed` seeds the random data filters: the same seed gives the CLI's\n"
           "`robicp register --seed` result bit for bit. weights=True keeps the last iteration's pairs and\n"
           "weights (Result.pairs, .weights, .reading); iterations=True every iteration's transform, weights\n"
           "and pairs (Result.iterations_trace). The GIL is released while it runs.")
      .def("filter_reading", &filter_reading, py::arg("reading"), py::arg("seed") = 1,
           "The reading after the pipeline's reading filters, as register(..., seed=seed) filters it: with\n"
           "align, a sweep over many starts or pipelines filters a reading once.")
      .def("align", &align, py::arg("filtered_reading"), py::arg("reference"), py::arg("initial") = py::none(),
           py::kw_only(), py::arg("weights") = false, py::arg("iterations") = false,
           "Registers a reading already filtered (filter_reading) onto a Reference from `initial`:\n"
           "register(ref, reading, T, seed=s) == align(filter_reading(reading, s), prepare_reference(ref, s), T).\n"
           "Raises robicp.Error if the Reference lacks normals this pipeline needs.")
      .def("__repr__", [](const Icp& icp) { return "<robicp.Pipeline " + py::repr(modules_of(icp)).cast<std::string>() + ">"; });
}
}  // namespace

void bind_pipeline(py::module_& m) {
  bind_result(m);
  bind_reference(m);
  bind_icp(m);
  m.def("default_config", &default_config_yaml,
        "The YAML of Pipeline.default() (the CLI's `robicp list --default-config`): a start for own configs.");
  m.def("paper_filters", &paper_filter_names, "The 14 outlier filter names of the paper's Table III, in its order.");
  m.def("paper_parameter", [](const std::string& name) -> py::object {
    const double p = paper_parameter(name);
    return std::isnan(p) ? py::none() : py::cast(p);
  }, py::arg("filter"), "Table III's 'All' parameter of a paper filter; None for L1 and L2.");
}

}  // namespace robicp::python
