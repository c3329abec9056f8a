// Triaxial runs from Python: run_triaxial, resume_triaxial, compare. Each checks its case before
// anything is written, runs without the GIL and stops on Ctrl-C into a resumable checkpoint.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <filesystem>

#include "core/error.hpp"
#include "python/bindings.hpp"
#include "triaxial/compare.hpp"
#include "triaxial/triaxial.hpp"

namespace flexmem::python {

namespace {

namespace fs = std::filesystem;
using triaxial::TriaxialCase;

void check(const TriaxialCase& c, const std::vector<std::string>& compared = {}) {
  try {
    triaxial::validate(c, compared);
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
}

triaxial::TriaxialOptions run_options(const fs::path& out, bool quiet, std::int64_t stop_after_steps) {
  triaxial::TriaxialOptions o;
  o.out_dir = out;
  o.quiet = quiet;
  o.stop_after_steps = stop_after_steps;
  return o;
}

std::string resume_hint(const fs::path& dir) {
  return "continue with flexmem.resume_triaxial('" + dir.string() + "') or flexmem triaxial --resume " + dir.string();
}

triaxial::TriaxialSummary run(const TriaxialCase& c, const fs::path& out, bool quiet, std::int64_t stop_after_steps) {
  check(c);
  triaxial::TriaxialSummary s;
  run_interruptible([&] { s = triaxial::run_triaxial(c, run_options(out, quiet, stop_after_steps)); }, resume_hint(out));
  return s;
}

triaxial::TriaxialSummary resume(const fs::path& dir, bool quiet, std::int64_t stop_after_steps) {
  triaxial::TriaxialSummary s;
  run_interruptible([&] { s = triaxial::resume_triaxial(dir, run_options(dir, quiet, stop_after_steps)); }, resume_hint(dir));
  return s;
}

std::vector<triaxial::BoundaryComparison> compare(const TriaxialCase& c, const fs::path& out,
                                                  const std::optional<std::vector<std::string>>& boundaries, bool quiet) {
  triaxial::CompareOptions o;
  o.out_dir = out;
  if (boundaries) {
    const std::vector<std::string> known = triaxial::lateral_boundary_names();
    for (const std::string& b : *boundaries) {
      if (std::find(known.begin(), known.end(), b) == known.end()) {
        std::string allowed;
        for (const auto& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
        throw py::value_error("compare: boundaries holds '" + b + "'; use some of " + allowed);
      }
    }
    o.boundaries = *boundaries;
  }
  check(c, o.boundaries);
  o.quiet = quiet;
  std::vector<triaxial::BoundaryComparison> rows;
  run_interruptible([&] { rows = triaxial::run_comparison(c, o); },
                    "call flexmem.compare with the same case and out='" + out.string() + "' again to continue");
  return rows;
}

}  // namespace

void bind_runs(py::module_& m) {
  using triaxial::TriaxialSummary;
  py::class_<TriaxialSummary>(m, "TriaxialSummary", "What run_triaxial and resume_triaxial return (read the folder with read_run).")
      .def_readonly("finished", &TriaxialSummary::finished, "False: stopped early (stop_after_steps), resumable")
      .def_readonly("stage", &TriaxialSummary::stage)
      .def_readonly("steps", &TriaxialSummary::steps)
      .def_readonly("particles", &TriaxialSummary::particles)
      .def_readonly("membrane_balls", &TriaxialSummary::membrane_balls, "membrane balls (ball) or nodes (fem); 0 for rigid")
      .def_readonly("time_step", &TriaxialSummary::time_step, "s")
      .def_readonly("wall_seconds", &TriaxialSummary::wall_seconds)
      .def_readonly("run_wall_seconds", &TriaxialSummary::run_wall_seconds)
      .def_readonly("particle_steps_per_second", &TriaxialSummary::particle_steps_per_second)
      .def_readonly("consolidated_porosity", &TriaxialSummary::consolidated_porosity)
      .def_readonly("consolidated_coordination", &TriaxialSummary::consolidated_coordination)
      .def_readonly("final_axial_strain", &TriaxialSummary::final_axial_strain)
      .def_readonly("final_q", &TriaxialSummary::final_q, "Pa")
      .def_readonly("peak_q", &TriaxialSummary::peak_q, "Pa")
      .def_readonly("final_volumetric_strain", &TriaxialSummary::final_volumetric_strain)
      .def_readonly("notes", &TriaxialSummary::notes)
      .def("__repr__", [](const TriaxialSummary& s) {
        return "<flexmem.TriaxialSummary " + std::string(s.finished ? "finished" : "stopped in stage " + s.stage) + ", " +
               std::to_string(s.steps) + " steps, peak q " + std::to_string(s.peak_q) + " Pa>";
      });

  using triaxial::ShearMeasures;
  py::class_<ShearMeasures>(m, "ShearMeasures", "Measures of one sheared run (compare.csv columns).")
      .def_readonly("peak_q", &ShearMeasures::peak_q, "Pa")
      .def_readonly("axial_strain_at_peak", &ShearMeasures::axial_strain_at_peak)
      .def_readonly("final_axial_strain", &ShearMeasures::final_axial_strain)
      .def_readonly("final_q", &ShearMeasures::final_q, "Pa")
      .def_readonly("final_volumetric_strain", &ShearMeasures::final_volumetric_strain)
      .def_readonly("max_barrelling", &ShearMeasures::max_barrelling)
      .def_readonly("anisotropy_at_peak", &ShearMeasures::anisotropy_at_peak)
      .def_readonly("max_anisotropy", &ShearMeasures::max_anisotropy);
  using triaxial::BoundaryComparison;
  py::class_<BoundaryComparison>(m, "BoundaryComparison", "One boundary of a compare run.")
      .def_readonly("boundary", &BoundaryComparison::boundary)
      .def_readonly("run_dir", &BoundaryComparison::run_dir)
      .def_readonly("measures", &BoundaryComparison::measures)
      .def_readonly("wall_seconds", &BoundaryComparison::wall_seconds, "s, the run's over all its segments (consolidation excluded), also when resumed or read back")
      .def_readonly("steps", &BoundaryComparison::steps)
      .def("__repr__", [](const BoundaryComparison& b) {
        return "<flexmem.BoundaryComparison " + b.boundary + ", peak q " + std::to_string(b.measures.peak_q) + " Pa>";
      });

  m.def("run_triaxial", &run, py::arg("case"), py::arg("out"), py::kw_only(), py::arg("quiet") = true,
        py::arg("stop_after_steps") = -1,
        "Runs the triaxial test of `case` into the folder `out` (an existing run there is replaced) and returns a\n"
        "TriaxialSummary. Ctrl-C writes a checkpoint and raises KeyboardInterrupt: resume_triaxial(out) continues.\n"
        "stop_after_steps >= 0 (testing): checkpoint and return unfinished after that many steps.");
  m.def("resume_triaxial", &resume, py::arg("dir"), py::kw_only(), py::arg("quiet") = true, py::arg("stop_after_steps") = -1,
        "Continues the stopped run in `dir` (as flexmem triaxial --resume) and returns a TriaxialSummary.");
  m.def("compare", &compare, py::arg("case"), py::arg("out"), py::kw_only(), py::arg("boundaries") = py::none(),
        py::arg("quiet") = true,
        "Runs the boundaries (default: rigid, ball, fem) on one consolidated specimen into `out` (as flexmem compare)\n"
        "and returns one BoundaryComparison each; called again with the same arguments it continues.");
}

}  // namespace flexmem::python
