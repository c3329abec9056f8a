// Studies from Python, as on the command line: compare_ensemble (flexmem compare --seeds), sweep
// (flexmem sweep: a Snakemake workflow) and stiffness (flexmem stiffness: Eq. 25 and the area term).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "dem/area_term.hpp"
#include "dem/membrane_stiffness.hpp"
#include "python/bindings.hpp"
#include "triaxial/compare_ensemble.hpp"
#include "triaxial/sweep_workflow.hpp"

namespace flexmem::python {

namespace {

namespace fs = std::filesystem;

}  // namespace

fs::path cli_executable() {
  if (const char* env = std::getenv("FLEXMEM_EXECUTABLE"); env && *env) {
    if (!fs::is_regular_file(env)) throw py::value_error(std::string("FLEXMEM_EXECUTABLE = '") + env + "' is not a file");
    return env;
  }
  for (const char* candidate : {FLEXMEM_BUILD_EXECUTABLE, FLEXMEM_INSTALLED_EXECUTABLE})
    if (fs::is_regular_file(candidate)) return candidate;
  throw Error(std::string("the flexmem program is neither at ") + FLEXMEM_BUILD_EXECUTABLE + " nor at " +
              FLEXMEM_INSTALLED_EXECUTABLE + "; set FLEXMEM_EXECUTABLE to its path");
}

std::vector<std::int64_t> seed_list(const py::handle& seeds) {
  if (py::isinstance<py::str>(seeds)) return as_value_error([&] { return triaxial::parse_seed_list(seeds.cast<std::string>()); });
  if (!py::isinstance<py::iterable>(seeds)) throw py::type_error("seeds must be a text like \"1-8\" or a list of integers");
  std::string text;
  for (py::handle s : seeds) {
    if (!py::isinstance<py::int_>(s) || py::isinstance<py::bool_>(s))
      throw py::type_error("seeds must be integers; got " + py::repr(s).cast<std::string>());
    text += (text.empty() ? "" : ",") + std::to_string(s.cast<std::int64_t>());
  }
  if (text.empty()) throw py::value_error("seeds is empty");
  return as_value_error([&] { return triaxial::parse_seed_list(text); });
}

namespace {

// A Python value as the TOML text --set and --vary take.
std::string toml_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    return py::repr(v).cast<std::string>();  // Python's shortest round-trip form is valid TOML
  }
  if (py::isinstance<py::str>(v)) {
    std::string out = "\"";
    for (char ch : v.cast<std::string>()) {
      if (ch == '"' || ch == '\\') out += '\\';
      out += ch;
    }
    return out + "\"";
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (py::handle e : v) out += (out.size() > 1 ? ", " : "") + toml_text(e);
    return out + "]";
  }
  throw py::type_error("a case value must be a number, bool, str or list; got " + py::repr(v).cast<std::string>());
}

py::dict compare_ensemble(const triaxial::TriaxialCase& c, const fs::path& out, const py::handle& seeds,
                          const std::optional<std::vector<std::string>>& boundaries, int jobs, int threads, bool plot,
                          bool quiet) {
  triaxial::CompareEnsembleOptions o;
  o.out_dir = out;
  o.seeds = seed_list(seeds);
  o.boundaries = boundaries ? *boundaries : std::vector<std::string>{"rigid", "ball", "fem"};
  o.jobs = jobs;
  o.threads = threads;
  o.plot = plot;
  o.quiet = quiet;
  o.executable = cli_executable();
  as_value_error([&] { triaxial::validate(c, o.boundaries); });
  triaxial::CompareEnsembleResult r;
  run_interruptible([&] { r = triaxial::run_compare_ensemble(c, o); },
                    "call flexmem.compare_ensemble with the same arguments again: finished seeds are reused");
  py::dict d;
  d["reused"] = r.reused;
  d["ran"] = r.ran;
  d["figures"] = r.figures;
  d["ensemble_csv"] = out / "ensemble.csv";
  d["differences_csv"] = out / "ensemble_differences.csv";
  return d;
}

py::list sweep(const std::optional<fs::path>& case_file, const fs::path& out, const py::dict& vary,
               const std::optional<py::handle>& seeds, const std::optional<py::dict>& set, bool quick) {
  triaxial::SweepOptions o;
  if (case_file) o.case_file = *case_file;
  o.out_dir = out;
  o.quick = quick;
  for (const auto& [key, values] : vary) {
    triaxial::SweepAxis axis;
    axis.key = key.cast<std::string>();
    if (!py::isinstance<py::list>(values) && !py::isinstance<py::tuple>(values))
      throw py::type_error("vary['" + axis.key + "'] must be a list of values");
    for (py::handle v : values) axis.values.push_back(toml_text(v));
    if (axis.values.empty()) throw py::value_error("vary['" + axis.key + "'] is empty");
    o.vary.push_back(axis);
  }
  if (o.vary.empty()) throw py::value_error("vary is empty: give at least one key and its values");
  if (set)
    for (const auto& [key, value] : *set) o.set.push_back(key.cast<std::string>() + "=" + toml_text(value));
  if (seeds && !seeds->is_none()) o.seeds = seed_list(*seeds);
  o.executable = cli_executable();
  const std::vector<triaxial::SweepRun> runs = as_value_error([&] { return triaxial::write_sweep_workflow(o); });
  py::list rows;
  for (const triaxial::SweepRun& r : runs) {
    py::dict d;
    d["group"] = r.group;
    d["seed"] = r.seed;
    d["set"] = r.set;
    rows.append(d);
  }
  return rows;
}

py::dict stiffness(double young_modulus, double poisson, double thickness) {
  as_value_error([&] { dem::membrane_lame(young_modulus, poisson, thickness); });  // E > 0, t > 0, -1 < nu < 0.5
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool pair_only = poisson <= 1.0 / 3.0;  // Eq. 25 gives Ks < 0 above 1/3
  py::dict d;
  d["normal_stiffness"] = pair_only ? dem::normal_stiffness(young_modulus, poisson, thickness) : nan;
  d["shear_stiffness"] = pair_only ? dem::shear_stiffness(young_modulus, poisson, thickness) : nan;
  d["area_model_normal_stiffness"] = dem::area_model_normal_stiffness(young_modulus, poisson, thickness);
  d["area_stiffness"] = dem::area_stiffness(young_modulus, poisson, thickness);
  return d;
}

}  // namespace

void bind_studies(py::module_& m) {
  m.def("compare_ensemble", &compare_ensemble, py::arg("case"), py::arg("out"), py::kw_only(), py::arg("seeds"),
        py::arg("boundaries") = py::none(), py::arg("jobs") = 1, py::arg("threads") = -1, py::arg("plot") = false,
        py::arg("quiet") = true,
        "As flexmem compare --seeds: the boundaries (default rigid, ball, fem) on one consolidated specimen per\n"
        "seed (seeds: \"1-8\" or a list), `jobs` flexmem processes at a time, then out/ensemble.csv (mean and\n"
        "standard error per boundary) and out/ensemble_differences.csv. Returns {reused, ran, figures, ...};\n"
        "called again it reuses finished seeds and continues the others.");
  m.def("sweep", &sweep, py::arg("case_file"), py::arg("out"), py::kw_only(), py::arg("vary"), py::arg("seeds") = py::none(),
        py::arg("set") = py::none(), py::arg("quick") = false,
        "As flexmem sweep: writes out/Snakefile (one flexmem triaxial job per combination of the `vary` values\n"
        "and seed, then flexmem ensemble) and out/ensemble_runs.csv; run it with snakemake --cores N -s out/Snakefile.\n"
        "vary = {'membrane.thickness': [0.3e-3, 0.6e-3]}; case_file None: the built-in case. Returns the runs.");
  m.def("stiffness", &stiffness, py::arg("young_modulus"), py::arg("poisson"), py::arg("thickness"),
        "As flexmem stiffness: Eq. 25's pair-bond stiffnesses (NaN for nu > 1/3, where Ks < 0) and the\n"
        "area-term model's bond and area stiffnesses (docs/area_term.md), N/m.");
  m.def("executable", &cli_executable, "The flexmem program that compare_ensemble and sweep jobs run.");
}

}  // namespace flexmem::python
