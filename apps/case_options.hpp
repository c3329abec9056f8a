#pragma once
// The options every case-driven command shares (triaxial, compare): the case file, --set,
// --quick, --threads, --no-plots, --quiet; and the figure step that may fail without failing the run.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "triaxial/case.hpp"

namespace flexmem::apps {

struct CaseOptions {
  std::string case_file;
  std::string out;   // output folder
  std::vector<std::string> set;  // --set key=value, in order
  bool quick = false, no_plots = false, quiet = false;
  int threads = -1;  // -1: the case's run.threads
};

// Registers CASE.toml (described by `case_help`), --out/-o (default o.out, described by
// `out_help`), --set, --quick, --no-plots, --quiet/-q and --threads.
void add_case_options(CLI::App& cmd, CaseOptions& o, const std::string& case_help, const std::string& out_help);

// The case file (or the built-in default) with --set, then --quick and --threads applied; validated as
// the template of a comparison of `compared` when that is given (triaxial::validate).
triaxial::TriaxialCase load_case(const CaseOptions& o, const std::vector<std::string>& compared = {});

// Runs scripts/plot_triaxial.py with `args` and prints `done` or why the figures are missing
// (the run's data is complete without them).
void draw_figures(const std::vector<std::string>& args, const std::string& done);

}  // namespace flexmem::apps
