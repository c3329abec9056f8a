#pragma once
// The parts of the Python module, one concern per file; module.cpp puts them together.
#include <pybind11/pybind11.h>

#include "core/error.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace flexmem::python {

namespace py = pybind11;

void bind_case(py::module_& m);          // case_binding.cpp: Case, its keys, case_keys()
void bind_runs(py::module_& m);          // run_binding.cpp: run_triaxial, resume_triaxial, compare
void bind_run_folder(py::module_& m);    // run_folder.cpp: read_run
void bind_verification(py::module_& m);  // verification_binding.cpp: verify, convergence
void bind_studies(py::module_& m);       // study_binding.cpp: compare_ensemble, sweep, stiffness
void bind_report(py::module_& m);        // report_binding.cpp: report

// The flexmem program that ensemble, sweep and report jobs run: $FLEXMEM_EXECUTABLE, else the one
// built beside this module, else the installed one (study_binding.cpp).
std::filesystem::path cli_executable();
// "1-8", "1,3" or [1, 3] -> the seeds of flexmem compare --seeds; ValueError / TypeError otherwise.
std::vector<std::int64_t> seed_list(const py::handle& seeds);

// Calls f, turning a library error (flexmem::Error: a bad key, value, seed list) into ValueError.
template <class F>
auto as_value_error(F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
}

// Runs `work` with the GIL released and SIGINT/SIGTERM caught (triaxial/stop_signal.hpp): a run
// stopped by Ctrl-C has written its checkpoint and returns; then KeyboardInterrupt is raised with
// `resume_hint` (SIGTERM is raised again, as if it had come after the checkpoint).
void run_interruptible(const std::function<void()>& work, const std::string& resume_hint);

}  // namespace flexmem::python
