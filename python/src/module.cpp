// The compiled half of `import multigrain` (pybind11): the analytic problems and their
// parameter specs, evaluation on NumPy arrays, the snapshot readers, `check`, and the study
// registry. The Python half (multigrain/__init__.py) turns these into keyword functions.
// Errors: ParameterError is a std::invalid_argument, which pybind11 raises as ValueError;
// an unreadable file is a RuntimeError. Long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "multigrain/analytic/problem.hpp"
#include "multigrain/check/check.hpp"
#include "multigrain/common/params.hpp"
#include "multigrain/readers/readers.hpp"
#include "multigrain/scenes/scenes.hpp"
#include "multigrain/studies/studies.hpp"

namespace py = pybind11;
using multigrain::ParamSpec;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> to_numpy(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::dict spec_dict(const ParamSpec& s) {
  py::dict d;
  d["name"] = s.name;
  d["kind"] = s.kind == multigrain::ParamKind::kChoice ? "choice"
              : s.kind == multigrain::ParamKind::kList ? "list"
                                                       : "number";
  d["default"] = s.default_value;
  d["unit"] = s.unit;
  d["help"] = s.help;
  d["range"] = s.range_text();
  d["choices"] = s.choices;
  return d;
}

py::list problems() {
  py::list out;
  for (const auto& p : multigrain::analytic::problems()) {
    py::dict d;
    d["name"] = p.name;
    d["summary"] = p.summary;
    d["default_t"] = p.default_t;
    d["default_x"] = p.default_x;
    py::list params;
    for (const auto& s : p.params) params.append(spec_dict(s));
    d["params"] = params;
    out.append(d);
  }
  return out;
}

py::dict evaluate(const std::string& name, const std::map<std::string, std::string>& params,
                  double t, const Array& x) {
  if (x.ndim() != 1)
    throw multigrain::ParameterError("x: a one-dimensional array of positions, not " +
                                     std::to_string(x.ndim()) + "-dimensional");
  const std::vector<double> xs(x.data(), x.data() + x.size());
  multigrain::Table table;
  {
    py::gil_scoped_release release;
    table = multigrain::analytic::evaluate(name, params, t, xs);
  }
  py::dict out;
  for (std::size_t c = 0; c < table.names.size(); ++c)
    out[py::str(table.names[c])] = to_numpy(table.columns[c]);
  return out;
}

/// A set's particles (the gas or mixture set, or a two-fluid dust phase): x0.., v0.., m, h, rho.
template <class Set>
void put_particles(py::dict& d, const Set& set, int dim) {
  for (int k = 0; k < dim; ++k) {
    d[py::str("x" + std::to_string(k))] = to_numpy(set.x[std::size_t(k)]);
    d[py::str("v" + std::to_string(k))] = to_numpy(set.v[std::size_t(k)]);
  }
  d["m"] = to_numpy(set.m);
  d["h"] = to_numpy(set.h);
  d["rho"] = to_numpy(set.rho);
}

py::dict snapshot_dict(const multigrain::solver::Snapshot& s) {
  py::dict d;
  d["dim"] = s.dim;
  d["t"] = s.t;
  put_particles(d, s, s.dim);
  if (!s.u.empty()) d["u"] = to_numpy(s.u);
  py::list eps;
  for (const auto& e : s.eps) eps.append(to_numpy(e));
  d["eps"] = eps;
  py::list phases;
  for (const auto& ph : s.dust_phases) {
    py::dict p;
    put_particles(p, ph, s.dim);
    phases.append(p);
  }
  d["dust_phases"] = phases;
  return d;
}

py::dict read_snapshot(const std::string& path, const std::string& format) {
  multigrain::readers::SnapshotFile f;
  {
    py::gil_scoped_release release;
    f = multigrain::readers::read_snapshot(path, format);
  }
  py::dict d = snapshot_dict(f.snapshot);
  d["format"] = f.format;
  d["scene"] = f.scene;
  d["params"] = f.params;
  d["header"] = f.header;
  d["counts"] = f.counts;
  d["notes"] = f.notes;
  return d;
}

std::string check(const std::string& problem, const std::map<std::string, std::string>& params,
                  const std::string& path, const std::string& format) {
  py::gil_scoped_release release;
  return multigrain::check::check_snapshot(problem, params, path, format).dump();
}

/// A list as the command line reads one (comma list or start:stop:count), so that a default
/// --x gives the same positions to the bit.
std::vector<double> number_list(const std::string& text, const std::string& what) {
  return multigrain::parse_number_list(text, what, 1000000);
}

std::vector<std::string> scene_params(const std::string& name) {
  std::vector<std::string> out;
  for (const auto& s : multigrain::scenes::find_scene(name).params) out.push_back(s.name);
  return out;
}

py::list studies() {
  py::list out;
  for (const auto& s : multigrain::studies::registry()) {
    py::dict d;
    d["name"] = s.name;
    d["scene"] = s.scene;
    d["summary"] = s.summary;
    d["set"] = s.set;
    d["params"] = s.params;
    py::dict axes;
    for (const auto& a : s.axes) {
      py::list labels;
      for (const auto& v : a.values) labels.append(v.label);
      axes[py::str(a.name)] = labels;
    }
    d["axes"] = axes;
    d["resolution"] = s.resolution;
    d["timed"] = s.timed;
    py::list checks;
    for (const auto& c : s.checks) {
      py::dict k;
      k["field"] = c.field;
      k["norm"] = c.norm;
      k["expected"] = c.value;
      k["tolerance"] = c.tolerance;
      k["reason"] = c.reason;
      checks.append(k);
    }
    d["checks"] = checks;
    out.append(d);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_multigrain, m) {
  m.doc() = "multigrain's compiled core; use the multigrain package";
  m.def("problems", &problems);
  m.def("evaluate", &evaluate, py::arg("name"), py::arg("params"), py::arg("t"), py::arg("x"));
  m.def("read_snapshot", &read_snapshot, py::arg("path"), py::arg("format") = "auto");
  m.def("check", &check, py::arg("problem"), py::arg("params"), py::arg("path"),
        py::arg("format") = "auto");
  m.def("scene_params", &scene_params, py::arg("name"));
  m.def("number_list", &number_list, py::arg("text"), py::arg("what"));
  m.def("studies", &studies);
}
