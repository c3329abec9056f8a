// Static verification from Python: verify (one case, as flexmem verify) and convergence (the
// radius-ratio study, as flexmem convergence). Options are keyword arguments named like the
// command-line options and checked by name: a wrong type or value raises naming both.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <map>
#include <optional>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "python/bindings.hpp"
#include "triaxial/stop_signal.hpp"
#include "verification/convergence_study.hpp"
#include "verification/output.hpp"

namespace flexmem::python {

namespace {

namespace fs = std::filesystem;
using verification::VerificationCase;

// The command-line options of flexmem verify / convergence, as keyword arguments.
struct VerificationOptions {
  VerificationCase c;
  std::string load = "tension", model = "ball", bond_length = "lattice", end_bonds = "full", restraint = "auto";
};

std::string shown(py::handle value) {
  return std::string(py::str(py::type::handle_of(value).attr("__name__"))) + " " + std::string(py::repr(value));
}
bool is_number(py::handle v) { return !PyBool_Check(v.ptr()) && (PyFloat_Check(v.ptr()) || PyIndex_Check(v.ptr())); }

// Applies the keyword arguments of `kwargs` not in `skip`; TypeError for unknown names and wrong types.
void apply(VerificationOptions& o, const py::kwargs& kwargs, const std::string& command) {
  std::map<std::string, double*> numbers = {
      {"ratio", &o.c.cylinder.ratio}, {"radius", &o.c.cylinder.radius}, {"height", &o.c.cylinder.height},
      {"youngs", &o.c.youngs},        {"poisson", &o.c.poisson},        {"thickness", &o.c.thickness},
      {"force", &o.c.force},          {"pressure", &o.c.pressure}};
  std::map<std::string, std::string*> texts = {{"load", &o.load},           {"model", &o.model},
                                               {"bond_length", &o.bond_length}, {"end_bonds", &o.end_bonds},
                                               {"restraint", &o.restraint}, {"mesh", &o.c.mesh_file}};
  for (auto [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (auto n = numbers.find(name); n != numbers.end()) {
      if (!is_number(value)) throw py::type_error(command + ": " + name + " must be a number, got " + shown(value));
      *n->second = value.cast<double>();
    } else if (auto t = texts.find(name); t != texts.end()) {
      if (name == "mesh" && py::isinstance(value, py::module_::import("os").attr("PathLike"))) {
        *t->second = value.cast<fs::path>().string();
      } else if (!PyUnicode_Check(value.ptr())) {
        throw py::type_error(command + ": " + name + " must be a string, got " + shown(value));
      } else {
        *t->second = value.cast<std::string>();
      }
    } else {
      std::string known;
      for (const auto& [k, v] : numbers) known += (known.empty() ? "" : ", ") + k;
      for (const auto& [k, v] : texts) known += ", " + k;
      throw py::type_error(command + ": unknown option '" + name + "'; options: " + known);
    }
  }
  as_value_error([&] {
    o.c.load = verification::parse_verification_load(o.load);
    o.c.model = verification::parse_membrane_model(o.model);
    o.c.bond_length = verification::parse_bond_length(o.bond_length);
    if (o.end_bonds != "full" && o.end_bonds != "half") throw Error("end_bonds = '" + o.end_bonds + "' is not allowed; use full or half");
    o.c.end_bond_factor = o.end_bonds == "full" ? 1.0 : 0.5;
    o.c.restraint = verification::parse_restraint(o.restraint);
    return 0;
  });
}

py::array_t<double> points(const std::vector<Eigen::Vector3d>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = v[i][k];
  return a;
}

py::dict result_dict(const verification::VerificationResult& r) {
  py::dict d;
  d["nodes"] = r.nodes;
  d["dofs"] = r.dofs;
  d["actual_ratio"] = r.actual_ratio;
  d["numeric"] = r.numeric;
  d["analytic"] = r.analytic;
  d["rel_error"] = r.rel_error;
  d["analytic_nominal"] = r.analytic_nominal;
  d["rel_error_nominal"] = r.rel_error_nominal;
  d["seconds"] = r.seconds;
  d["solve_seconds"] = r.solve_seconds;
  d["symmetry_reaction"] = r.symmetry_reaction;
  d["residual"] = r.residual;
  d["height"] = r.geometry.height;
  d["perimeter_radius"] = r.geometry.perimeter_radius;
  for (const auto& [key, value] : r.extras) d[py::str(key)] = value;
  if (!r.mesh.nodes.empty()) {
    d["mesh_nodes"] = points(r.mesh.nodes);
    py::array_t<std::int64_t> tri({static_cast<py::ssize_t>(r.mesh.triangles.size()), py::ssize_t{3}});
    auto w = tri.mutable_unchecked<2>();
    for (std::size_t i = 0; i < r.mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = r.mesh.triangles[i][k];
    d["mesh_triangles"] = tri;
    d["displacements"] = points(r.displacements);
    d["profile_z"] = py::array(py::cast(r.profile.z));
    d["profile_u_r"] = py::array(py::cast(r.profile.u_r));
    d["profile_u_z"] = py::array(py::cast(r.profile.u_z));
  }
  return d;
}

py::dict verify(const std::optional<fs::path>& out, const py::kwargs& kwargs) {
  VerificationOptions o;
  apply(o, kwargs, "verify");
  as_value_error([&] {
    verification::validate(o.c);
    if (out) io::ensure_writable_directory(*out);  // fail before the solve, not after
    return 0;
  });
  verification::VerificationResult r;
  run_interruptible([&] {
    r = verification::run_verification(o.c);
    if (out) verification::write_verification_outputs(*out, o.c, r);
  }, "nothing was written; call verify again");
  return result_dict(r);
}

py::list convergence(const fs::path& out, const std::optional<std::vector<double>>& ratios, const std::vector<std::string>& models,
                     const std::vector<std::string>& loads, bool quick, bool plot, const py::kwargs& kwargs) {
  VerificationOptions o;
  for (const char* name : {"load", "model"})
    if (kwargs.contains(name)) throw py::type_error(std::string("convergence: use ") + name + "s=[...], not " + name);
  apply(o, kwargs, "convergence");
  verification::ConvergenceStudy study;
  study.base = o.c;
  if (ratios) study.ratios = *ratios;
  else if (quick) study.ratios = verification::quick_ratios();
  as_value_error([&] {
    study.models.clear();
    for (const auto& m : models) study.models.push_back(verification::parse_membrane_model(m));
    study.loads.clear();
    for (const auto& l : loads) study.loads.push_back(verification::parse_verification_load(l));
    for (double ratio : study.ratios) {
      VerificationCase one = study.base;
      one.cylinder.ratio = ratio;
      verification::validate(one);
    }
    io::ensure_writable_directory(out);
    return 0;
  });
  study.plot = plot;
  std::vector<verification::ConvergenceRow> rows;
  run_interruptible([&] {
    rows = verification::run_convergence_study(study, out, [&](const verification::ConvergenceRow& row) {
      if (triaxial::StopSignalGuard::stop_requested())
        throw Error("convergence stopped after " + verification::to_string(row.model) + " at R/r = " + std::to_string(row.ratio));
    });
  }, "convergence.csv was not written; call convergence again");
  py::list list;
  for (const auto& row : rows) {
    py::dict d = result_dict(row.result);
    d["ratio"] = row.ratio;
    d["model"] = verification::to_string(row.model);
    d["load"] = verification::to_string(row.load);
    list.append(d);
  }
  return list;
}

}  // namespace

void bind_verification(py::module_& m) {
  m.def("verify", &verify, py::kw_only(), py::arg("out") = py::none(),
        "verify(*, out=None, load='tension', model='ball', ratio=35, radius=0.025, height=0.098, youngs=1.25e6,\n"
        "       poisson=0.2, thickness=3e-4, force=0.1, pressure=100, mesh='', bond_length='lattice',\n"
        "       end_bonds='full', restraint='auto')\n"
        "One static verification case (as flexmem verify) against the analytical solution; returns a dict with the\n"
        "numbers (numeric, analytic, rel_error, ...) and the mesh, displacements and ring profile as arrays. With out,\n"
        "writes summary.json, profile.csv, result.h5 and result.xdmf there.");
  m.def("convergence", &convergence, py::arg("out"), py::kw_only(), py::arg("ratios") = py::none(),
        py::arg("models") = std::vector<std::string>{"ball", "fem"}, py::arg("loads") = std::vector<std::string>{"tension"},
        py::arg("quick") = false, py::arg("plot") = false,
        "The radius-ratio study (as flexmem convergence) into out/convergence.csv (and .png if plot); returns one dict per\n"
        "(ratio, model, load) like verify's. Further keyword arguments as verify's (radius, youngs, ...).");
}

}  // namespace flexmem::python
