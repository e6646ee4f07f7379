// The compiled part of the Python package `fdaqc` (python/fdaqc/__init__.py is the public face):
// thin pybind11 wrappers over the framework's public API, so Python gets the very numbers of the
// CLI. Configs arrive as (config file or "", --set overrides, name for messages): the package
// turns keyword options and config dicts into the CLI's `--set` overrides, so a bad key fails
// with the CLI's message. Records (fdaqc/core/record.h) cross as JSON (record_to_json, the
// `--json` writer) and become dicts with the same field names; arrays cross as numpy copies.
// Every long call releases the GIL.
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/config/run_config.h"
#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/core/status.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/io/validation.h"
#include "fdaqc/pipeline/analyze.h"
#include "fdaqc/pipeline/cluster_stage.h"
#include "fdaqc/pipeline/inspect.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/morph_pair.h"
#include "fdaqc/pipeline/morph_run.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"

namespace py = pybind11;

namespace fdaqc::python {

namespace {

/// A config as the package hands it over: a YAML file (or "" for the defaults), the `--set`
/// overrides, and the name errors use when there is no file.
struct ConfigRequest {
  std::string path;
  std::vector<std::string> overrides;
  std::string name = "<command line>";
};

LoadedConfig load(const ConfigRequest& r) {
  // Keywords and set= are typed by the user: a relative file path in them is read from the
  // current folder, as the CLI's --set (user_override).
  const std::vector<std::string> overrides = user_overrides(r.overrides);
  if (!r.path.empty()) return load_run_config(r.path, overrides);
  return parse_run_config("", r.name, std::filesystem::current_path().string(), overrides);
}

py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::array_t<double> to_numpy(const Points2& p) {
  py::array_t<double> out({static_cast<py::ssize_t>(p.rows()), py::ssize_t{2}});
  auto v = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    v(i, 0) = p(i, 0);
    v(i, 1) = p(i, 1);
  }
  return out;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& x) {
  py::array_t<double> out(static_cast<py::ssize_t>(x.size()));
  auto v = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < x.size(); ++i) v(i) = x(i);
  return out;
}

py::array_t<std::complex<double>> to_numpy(const Eigen::VectorXcd& x) {
  py::array_t<std::complex<double>> out(static_cast<py::ssize_t>(x.size()));
  auto v = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < x.size(); ++i) v(i) = x(i);
  return out;
}

py::array_t<int> to_numpy(const std::vector<int>& x) {
  py::array_t<int> out(static_cast<py::ssize_t>(x.size()));
  auto v = out.mutable_unchecked<1>();
  for (size_t i = 0; i < x.size(); ++i) v(static_cast<py::ssize_t>(i)) = x[i];
  return out;
}

py::array_t<int> faces_to_numpy(const TriMesh& mesh) {
  py::array_t<int> out({static_cast<py::ssize_t>(mesh.n_faces()), py::ssize_t{3}});
  auto v = out.mutable_unchecked<2>();
  for (Eigen::Index f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) v(f, k) = mesh.faces(f, k);
  return out;
}

/// An (N, 2) array of real numbers as Points2. Anything else is refused, naming `what`:
/// TypeError for a dtype that is not float or integer (bool, complex, strings, objects),
/// ValueError for another shape. NaN and ±inf are passed on: the callers' validation names them.
Points2 points_from_numpy(const py::handle& obj, const std::string& what) {
  py::array arr;
  try {
    arr = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!arr) throw py::type_error(what + ": expected a numpy array of shape (N, 2)");
  const char kind = arr.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(what + ": expected real numbers (float or integer dtype), got dtype " +
                         py::str(arr.dtype()).cast<std::string>());
  std::string shape = "(";
  for (py::ssize_t d = 0; d < arr.ndim(); ++d)
    shape += (d ? ", " : "") + std::to_string(arr.shape(d));
  shape += arr.ndim() == 1 ? ",)" : ")";
  if (arr.ndim() != 2 || arr.shape(1) != 2)
    throw py::value_error(what + ": expected an array of shape (N, 2), got shape " + shape);
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
  auto v = a.unchecked<2>();
  Points2 p(v.shape(0), 2);
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    p(i, 0) = v(i, 0);
    p(i, 1) = v(i, 1);
  }
  return p;
}

/// A specimen from arrays, cleaned and checked as a loaded one is (io/dataset.h): repeated
/// points removed, the rules of docs/method.md §2 checked, the outline made counter-clockwise,
/// landmarks checked against it (a NaN row is a missing landmark, an error by default).
Specimen specimen_from_numpy(const py::handle& outline, const py::handle& landmarks,
                             const std::string& id, const std::string& label,
                             const std::vector<std::string>& landmark_names,
                             const ConfigRequest& config) {
  if (id.empty()) throw py::value_error("Specimen: id must not be empty");
  const std::string what = "specimen '" + id + "'";
  const LoadedConfig loaded = load(config);
  const io::DatasetOptions& o = loaded.config.dataset.loading;
  Specimen sp;
  sp.id = id;
  sp.label = label;
  sp.source = "<numpy>";
  sp.outline.points = points_from_numpy(outline, what + ": outline");
  if (!landmarks.is_none()) {
    sp.landmarks.points = points_from_numpy(landmarks, what + ": landmarks");
    for (Eigen::Index k = 0; k < sp.landmarks.points.rows(); ++k)
      sp.landmarks.missing.push_back(!std::isfinite(sp.landmarks.points(k, 0)) ||
                                     !std::isfinite(sp.landmarks.points(k, 1)));
    if (!landmark_names.empty() &&
        landmark_names.size() != static_cast<size_t>(sp.landmarks.points.rows()))
      throw py::value_error(what + ": " + std::to_string(landmark_names.size()) +
                            " landmark names for " + std::to_string(sp.landmarks.points.rows()) +
                            " landmarks");
    sp.landmarks.names = landmark_names;
  } else if (!landmark_names.empty()) {
    throw py::value_error(what + ": landmark names without landmarks");
  }
  for (Eigen::Index i = 0; i < sp.outline.points.rows(); ++i)
    if (!std::isfinite(sp.outline.points(i, 0)) || !std::isfinite(sp.outline.points(i, 1)))
      throw InputError(what + ": outline point " + std::to_string(i) + " is not finite");
  io::normalize_outline(sp.outline);
  validate_outline(sp.outline, what, o.min_outline_points);
  sp.outline_reversed = orient_counter_clockwise(sp.outline);
  io::check_landmarks(sp.outline, sp.landmarks, what, o.landmarks);
  return sp;
}

py::dict correspondence_dict(const RegistrationResult& res, const SrvfCurve& source,
                             const SrvfCurve& target) {
  const int n = static_cast<int>(source.original.points.rows());
  Eigen::VectorXd t(n);
  for (int i = 0; i < n; ++i) t(i) = static_cast<double>(i) / n;
  py::dict c;
  c["t"] = to_numpy(t);
  c["u"] = to_numpy(res.correspondence_at_samples());
  c["source"] = to_numpy(source.original.points);
  c["target"] = to_numpy(boundary_targets(res, target));
  return c;
}

/// `fdaqc register SOURCE TARGET --json`, as a dict with the same keys; the correspondence as
/// arrays (t, u, source, target) and the warp γ on the N+1 grid points.
py::dict register_pair(const Specimen& a, const Specimen& b, const ConfigRequest& config) {
  py::dict d;
  RegistrationResult res;
  SrvfCurve ca, cb;
  double ms = 0.0;
  std::string registrar;
  int n = 0;
  std::size_t boundary = 0;  // boundary landmark pairs (registration constraints)
  {
    py::gil_scoped_release release;
    const LoadedConfig loaded = load(config);
    const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
    n = loaded.config.dataset.n_samples;
    registrar = loaded.config.registrar.type;
    ca = prepare_srvf_curve(a.outline, n);
    cb = prepare_srvf_curve(b.outline, n);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<double> la = boundary_arc_parameters(a, ca);
    boundary = la.size();
    res = register_specimens(*pipeline.registrar, a, ca, la, b, cb, boundary_arc_parameters(b, cb));
    ms = ms_since(start);
  }
  d["registrar"] = registrar;
  d["source"] = a.id;
  d["target"] = b.id;
  d["n_samples"] = n;
  d["shift"] = res.shift;
  d["boundary_landmarks"] = boundary;
  d["shift_samples"] = res.shift_samples;
  d["rotation_deg"] = res.rotation * 180.0 / M_PI;
  d["inner_product"] = res.inner_product;
  d["distance"] = res.distance;
  d["status"] = to_string(res.status);
  d["time_ms"] = ms;
  d["correspondence"] = correspondence_dict(res, ca, cb);
  d["gamma"] = to_numpy(res.gamma);
  d["target_outline"] = to_numpy(cb.original.points);
  return d;
}

Provenance python_provenance(const LoadedConfig& loaded, const std::string& call, int threads) {
  Provenance p;
  p.command_line = {"python3", "fdaqc." + call};
  if (!loaded.file.empty() && loaded.file[0] != '<') p.command_line.push_back(loaded.file);
  p.seed = loaded.config.seed;
  p.threads = threads;
  p.extra_dependencies = builtin_plugin_dependency_versions();
  return p;
}

/// `fdaqc map SOURCE TARGET --json`: the summary record (summary.json's fields) plus the mesh,
/// its image, μ per face and the correspondence. With `out`, the run folder of `fdaqc map --out`.
py::dict map_pair_py(const Specimen& a, const Specimen& b, const ConfigRequest& config,
                     const std::string& out) {
  LoadedConfig loaded;
  MapComputation m;
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    loaded = load(config);
    const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
    m = compute_map(loaded, pipeline, a, b);
    summary = record_to_json(m.summary);
    if (!out.empty()) {
      RunFolder folder(out);
      folder.write_resolved_config(pipeline.resolved);
      folder.start(python_provenance(loaded, "map", 1));
      write_map_outputs(loaded, m, folder);
      folder.finish(m.summary.status);
    }
  }
  py::dict d = from_json(summary);
  const TriMesh& mesh = m.source.mesh.mesh;
  d["vertices"] = to_numpy(mesh.vertices);
  d["faces"] = faces_to_numpy(mesh);
  d["boundary_loop"] = to_numpy(mesh.boundary_loop);
  d["landmark_vertices"] = to_numpy(mesh.landmark_vertices);
  d["mapped"] = to_numpy(m.mapping.map.mapped);
  d["mu"] = to_numpy(m.mapping.map.mu);
  d["source_landmarks"] = to_numpy(m.source.landmarks);
  d["target_landmarks"] = to_numpy(m.target.landmarks);
  d["target_outline"] = to_numpy(m.target.curve.original.points);
  d["correspondence"] = correspondence_dict(m.mapping.registration, m.source.curve, m.target.curve);
  d["gamma"] = to_numpy(m.mapping.registration.gamma);
  py::list log;
  for (const auto& it : m.mapping.map.log) {
    py::dict row;
    row["iteration"] = it.iteration;
    row["flipped_faces"] = it.flipped_faces;
    row["mean_abs_mu"] = it.mean_abs_mu;
    row["max_abs_mu"] = it.max_abs_mu;
    log.append(row);
  }
  d["corrector_log"] = log;
  return d;
}

/// The morph of one pair (the `morph` task's options steps and untangle_rounds), written into
/// `out` as `fdaqc morph` writes it; the summary (summary.json: frames and transitions records)
/// with each frame's vertices, boundary and μ and each step's Δ_A and Δ_p per face.
py::dict morph_pair_py(const Specimen& a, const Specimen& b, const ConfigRequest& config,
                       const std::string& out) {
  PairMorph pm;
  PreparedShape sa, sb;
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    const LoadedConfig loaded = load(config);
    const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
    const RunConfig& c = loaded.config;
    MorphOptions options;
    options.steps = c.morph.steps;
    options.untangle_rounds = c.morph.untangle_rounds;
    options.validate();
    sa = prepare_shape(a, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks);
    sb = prepare_shape(b, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks);
    LbsSystems systems = make_lbs_systems(sa, *pipeline.beltrami_solver);
    pm = morph_pair(sa, sb, *pipeline.registrar, *pipeline.overlap_corrector, systems, options);
    RunFolder folder(out);
    folder.write_resolved_config(pipeline.resolved);
    folder.start(python_provenance(loaded, "morph", 1));
    summary = write_morph_outputs(folder, "", sa, sb, pm, pipeline, c.morph.figures);
    folder.finish(to_string(pm.morph.status));
  }
  py::dict d = from_json(summary);
  d["vertices"] = to_numpy(sa.mesh.mesh.vertices);
  d["faces"] = faces_to_numpy(sa.mesh.mesh);
  d["mu"] = to_numpy(pm.mapping.map.mu);
  py::list frames;
  for (const auto& f : pm.morph.frames) {
    py::dict fr;
    fr["tau"] = f.tau;
    fr["vertices"] = to_numpy(f.vertices);
    fr["boundary"] = to_numpy(f.boundary);
    fr["mu"] = to_numpy(f.mu);
    frames.append(fr);
  }
  d["frame_arrays"] = frames;
  py::list steps;
  for (const auto& t : pm.morph.transitions) {
    py::dict st;
    st["area_change"] = to_numpy(t.area_change);
    st["rotation_change"] = to_numpy(t.rotation_change);
    steps.append(st);
  }
  d["transition_arrays"] = steps;
  return d;
}

int worker_threads(int configured) {
  return configured > 0 ? configured
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// `fdaqc run CONFIG --out DIR [--threads N]`: any task of a config into a run folder.
std::string run_config(const ConfigRequest& config, const std::string& out, int threads_arg) {
  py::gil_scoped_release release;
  LoadedConfig loaded = load(config);
  if (threads_arg >= 0) loaded.config.threads = threads_arg;
  const int threads = worker_threads(loaded.config.threads);
  ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
  pipeline.resolved["threads"] = loaded.config.threads;
  RunFolder folder(out);
  folder.write_resolved_config(pipeline.resolved);
  folder.start(python_provenance(loaded, "run", threads));
  try {
    const std::string& task = loaded.config.task;
    if (task == "inspect") {
      run_inspect(loaded, folder);
    } else if (task == "map") {
      run_map_task(loaded, pipeline, folder);
    } else if (task == "analyze") {
      AnalyzeRequest request;
      request.threads = threads;
      run_analyze(loaded, pipeline, request, folder);
    } else if (task == "morph") {
      run_morph(loaded, pipeline, folder);
    } else {
      throw ConfigError(loaded.file + ": task '" + task + "' is not available");
    }
  } catch (const std::exception& e) {
    folder.log(std::string("error: ") + e.what());
    try {
      folder.finish("failed");
    } catch (const std::exception&) {
    }
    throw;
  }
  folder.finish("success");
  return folder.path().string();
}

Eigen::MatrixXd square_from_numpy(const py::handle& obj, const std::string& what, size_t n) {
  py::array arr;
  try {
    arr = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!arr) throw py::type_error(what + ": expected a numpy array");
  const char kind = arr.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(what + ": expected real numbers (float or integer dtype), got dtype " +
                         py::str(arr.dtype()).cast<std::string>());
  if (arr.ndim() != 2 || arr.shape(0) != static_cast<py::ssize_t>(n) ||
      arr.shape(1) != static_cast<py::ssize_t>(n))
    throw py::value_error(what + ": expected a " + std::to_string(n) + " by " + std::to_string(n) +
                          " matrix (one row and column per id)");
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
  auto v = a.unchecked<2>();
  Eigen::MatrixXd m(n, n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) m(i, j) = v(i, j);
  return m;
}

/// `fdaqc cluster`: the clustering stage on given matrices, into a run folder.
std::string cluster_matrices(const py::handle& boundary, const py::handle& interior,
                             const std::vector<std::string>& ids,
                             const std::vector<std::string>& labels,
                             const std::string& boundary_name, const std::string& interior_name,
                             const std::vector<std::pair<int, int>>& non_bijective,
                             bool non_bijective_known, const ConfigRequest& config,
                             const std::string& out, int threads_arg) {
  if (labels.size() != ids.size())
    throw py::value_error("cluster: " + std::to_string(labels.size()) + " labels for " +
                          std::to_string(ids.size()) + " ids");
  ClusterStageInput input;
  input.ids = ids;
  input.labels = labels;
  input.boundary = square_from_numpy(boundary, "cluster: boundary", ids.size());
  if (!interior.is_none())
    input.interior = square_from_numpy(interior, "cluster: interior", ids.size());
  input.boundary_name = boundary_name;
  input.interior_name = interior_name;
  input.non_bijective = non_bijective;
  input.non_bijective_known = non_bijective_known;
  for (const auto& [s, t] : non_bijective)
    if (s < 0 || t < 0 || s >= static_cast<int>(ids.size()) || t >= static_cast<int>(ids.size()))
      throw py::value_error("cluster: non_bijective pair (" + std::to_string(s) + ", " +
                            std::to_string(t) + ") is not a pair of indices of ids");
  py::gil_scoped_release release;
  const LoadedConfig loaded = load(config);
  const int threads = worker_threads(threads_arg >= 0 ? threads_arg : loaded.config.threads);
  const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
  RunFolder folder(out);
  folder.write_resolved_config(pipeline.resolved);
  folder.start(python_provenance(loaded, "cluster", threads));
  try {
    run_cluster_stage(input, loaded.config.analysis, *pipeline.clusterer,
                      loaded.config.clusterer.type, loaded.config.seed, folder, threads);
  } catch (const std::exception& e) {
    folder.log(std::string("error: ") + e.what());
    try {
      folder.finish("failed");
    } catch (const std::exception&) {
    }
    throw;
  }
  folder.finish("success");
  return folder.path().string();
}

/// `fdaqc plugins --json`.
py::object plugins() {
  const Registries& regs = builtin_registries();
  nlohmann::json out = nlohmann::json::object();
  regs.for_each([&](const auto& registry) {
    nlohmann::json family = nlohmann::json::array();
    for (const auto& name : registry.names()) {
      const auto& e = registry.entry(name);
      nlohmann::json options = nlohmann::json::array();
      for (const auto& o : e.options)
        options.push_back({{"name", o.name},
                           {"type", o.type},
                           {"default", o.default_value},
                           {"allowed", o.allowed},
                           {"doc", o.doc}});
      family.push_back({{"name", name}, {"summary", e.summary}, {"options", options}});
    }
    out[registry.family()] = family;
  });
  return from_json(out);
}

py::dict matrix_csv(const std::string& path) {
  const analysis::LabelledMatrix m = analysis::read_matrix_csv(path);
  py::array_t<double> values(
      {static_cast<py::ssize_t>(m.values.rows()), static_cast<py::ssize_t>(m.values.cols())});
  auto v = values.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.values.rows(); ++i)
    for (Eigen::Index j = 0; j < m.values.cols(); ++j) v(i, j) = m.values(i, j);
  py::dict d;
  d["ids"] = m.ids;
  d["values"] = values;
  return d;
}

}  // namespace

}  // namespace fdaqc::python

PYBIND11_MODULE(_fdaqc, m) {
  using namespace fdaqc;
  using namespace fdaqc::python;
  m.doc() = "fdaqc's compiled core; use the package fdaqc.";

  // Bad input and bad configs are ValueErrors (their text is the CLI's message), unreadable
  // files OSErrors, numerical failures RuntimeErrors.
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<IOError> io_error(m, "FileError", PyExc_OSError);
  static py::exception<SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const IOError& e) {
      PyErr_SetString(io_error.ptr(), e.what());
    } catch (const SolverError& e) {
      PyErr_SetString(solver_error.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  py::class_<ConfigRequest>(m, "ConfigRequest")
      .def(py::init([](std::string path, std::vector<std::string> overrides, std::string name) {
             return ConfigRequest{std::move(path), std::move(overrides), std::move(name)};
           }),
           py::arg("path"), py::arg("overrides"), py::arg("name"))
      .def_readonly("path", &ConfigRequest::path)
      .def_readonly("overrides", &ConfigRequest::overrides)
      .def_readonly("name", &ConfigRequest::name);

  py::class_<Specimen>(m, "Specimen")
      .def(py::init([](const py::object& outline, const py::object& landmarks, std::string id,
                       std::string label, std::vector<std::string> names,
                       const ConfigRequest& config) {
             return specimen_from_numpy(outline, landmarks, id, label, names, config);
           }),
           py::arg("outline"), py::arg("landmarks") = py::none(), py::arg("id") = "specimen",
           py::arg("label") = "", py::arg("landmark_names") = std::vector<std::string>{},
           py::arg("config") = ConfigRequest{})
      .def_readonly("id", &Specimen::id)
      .def_readonly("label", &Specimen::label)
      .def_readonly("source", &Specimen::source)
      .def_readonly("outline_reversed", &Specimen::outline_reversed)
      .def_readonly("scale", &Specimen::scale)
      .def_property_readonly("outline",
                             [](const Specimen& s) { return to_numpy(s.outline.points); })
      .def_property_readonly("landmarks",
                             [](const Specimen& s) { return to_numpy(s.landmarks.points); })
      .def_property_readonly("landmark_names", [](const Specimen& s) { return s.landmarks.names; })
      .def_property_readonly("area", [](const Specimen& s) { return signed_area(s.outline); })
      .def_property_readonly("perimeter", [](const Specimen& s) { return perimeter(s.outline); })
      .def("__repr__", [](const Specimen& s) {
        return "<fdaqc.Specimen '" + s.id + "': " + std::to_string(s.outline.size()) +
               " outline points, " + std::to_string(s.landmarks.size()) + " landmarks>";
      });

  m.def(
      "load_specimen",
      [](const std::string& spec, const ConfigRequest& config) {
        py::gil_scoped_release release;
        return io::load_specimen(spec, load(config).config.dataset.loading);
      },
      py::arg("spec"), py::arg("config"));
  m.def(
      "load_dataset",
      [](const std::string& manifest, const ConfigRequest& config) {
        py::gil_scoped_release release;
        return io::load_dataset(manifest, load(config).config.dataset.loading);
      },
      py::arg("manifest"), py::arg("config"));
  m.def(
      "resolved_config",
      [](const ConfigRequest& config) {
        const LoadedConfig loaded = load(config);
        const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
        YAML::Emitter e;
        e << pipeline.resolved;
        return std::string(e.c_str()) + "\n";
      },
      py::arg("config"));
  m.def("register_pair", &register_pair, py::arg("source"), py::arg("target"), py::arg("config"));
  m.def("map_pair", &map_pair_py, py::arg("source"), py::arg("target"), py::arg("config"),
        py::arg("out"));
  m.def("morph_pair", &morph_pair_py, py::arg("source"), py::arg("target"), py::arg("config"),
        py::arg("out"));
  m.def("run", &run_config, py::arg("config"), py::arg("out"), py::arg("threads"));
  m.def("cluster", &cluster_matrices, py::arg("boundary"), py::arg("interior"), py::arg("ids"),
        py::arg("labels"), py::arg("boundary_name"), py::arg("interior_name"),
        py::arg("non_bijective"), py::arg("non_bijective_known"), py::arg("config"), py::arg("out"),
        py::arg("threads"));
  m.def("plugins", &plugins);
  m.def("read_matrix_csv", &matrix_csv, py::arg("path"));
  m.attr("__version__") = FDAQC_VERSION;
}
