// flexmem.report: the whole report (flexmem report) from Python, resumable like the command.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "python/bindings.hpp"
#include "report/report.hpp"

namespace flexmem::python {

namespace {

std::filesystem::path report(const std::filesystem::path& out, bool quick, const std::optional<py::handle>& seeds, int threads,
                             int jobs, bool quiet) {
  if (threads < 1) throw py::value_error("threads = " + std::to_string(threads) + ": give 1 or more OpenMP threads per run");
  if (jobs < 1) throw py::value_error("jobs = " + std::to_string(jobs) + ": give 1 or more processes at a time");
  report::ReportOptions o;
  o.out_dir = out;
  o.quick = quick;
  if (seeds && !seeds->is_none()) o.seeds = seed_list(*seeds);
  o.threads = threads;
  o.jobs = jobs;
  o.quiet = quiet;
  o.executable = cli_executable();
  std::filesystem::path index;
  run_interruptible(
      [&] {
        index = report::run_report(o, [quiet](const std::string& line) {
          if (!quiet) std::printf("%s\n", line.c_str());
        });
      },
      "call flexmem.report with the same out again: finished sections and runs are reused");
  return index;
}

}  // namespace

void bind_report(py::module_& m) {
  m.def("report", &report, py::arg("out"), py::kw_only(), py::arg("quick") = false, py::arg("seeds") = py::none(),
        py::arg("threads") = 1, py::arg("jobs") = 1, py::arg("quiet") = true,
        "As flexmem report: runs (or reuses) every section of the paper's §4-§8 into `out` and returns the path of\n"
        "out/index.html. quick: the small sizes (minutes); seeds: \"1-4\" or a list (default 1 quick, 1-4 full).");
}

}  // namespace flexmem::python
