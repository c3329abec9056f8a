#include "apps/case_options.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "io/plot_script.hpp"

namespace flexmem::apps {

void add_case_options(CLI::App& cmd, CaseOptions& o, const std::string& case_help, const std::string& out_help) {
  cmd.add_option("case", o.case_file, case_help)->check(CLI::ExistingFile);
  cmd.add_option("--out,-o", o.out, out_help)->capture_default_str();
  cmd.add_option("--set", o.set, "override one case key, as if edited in the file: --set membrane.thickness=0.6e-3 (repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  cmd.add_flag("--quick", o.quick, "small fast version: ~150 particles, to at most 3 % axial strain");
  cmd.add_flag("--no-plots", o.no_plots, "do not draw the figures (scripts/plot_triaxial.py)");
  cmd.add_flag("--quiet,-q", o.quiet, "no progress lines");
  cmd.add_option("--threads", o.threads, "OpenMP threads (overrides run.threads; 0 = automatic: the fastest count, timed while running)")->check(CLI::Range(0, 1024));
}

triaxial::TriaxialCase load_case(const CaseOptions& o, const std::vector<std::string>& compared) {
  const std::vector<triaxial::CaseOverride> overrides = triaxial::parse_case_overrides(o.set);
  triaxial::TriaxialCase c = triaxial::load_triaxial_case(o.case_file, overrides, o.quick, compared);
  if (o.threads >= 0) c.run.threads = o.threads;
  return c;
}

void draw_figures(const std::vector<std::string>& args, const std::string& done) {
  try {
    io::run_plot_script("plot_triaxial.py", args);
    std::printf("figures: %s\n", done.c_str());
  } catch (const Error& e) {
    std::printf("figures: %s\n", e.what());
  }
}

}  // namespace flexmem::apps
