// `flexmem report`: the paper's §4-§8 rerun (or reused) into one self-contained DIR/index.html.
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "report/report.hpp"

namespace flexmem::apps {

void add_report_command(CLI::App& app) {
  auto o = std::make_shared<report::ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Run (or reuse) everything the paper's sections 4-8 show and write one self-contained DIR/index.html:\n"
      "Table 3, the radius-ratio study, the clamped-pressure profile, the triaxial comparisons T1/T2 and M1-M3\n"
      "with ensemble statistics, and the paper's claims with verdicts. Interrupted, the same command resumes.");
  cmd->add_flag("--quick", o->quick, "small sizes for checking the pipeline (a few minutes): R/r 10-20, ~150-particle "
                                     "specimens to at most 3 %");
  cmd->add_option("--seeds", o->seeds, "comma-separated packing seeds of the triaxial ensembles (default: 1 with "
                                       "--quick, else 1,2,3,4)")
      ->delimiter(',');
  cmd->add_option("--threads", o->threads, "OpenMP threads per triaxial run (0 = automatic: the fastest count, timed while running)")->capture_default_str();
  cmd->add_option("--jobs,-j", o->jobs, "triaxial runs at a time, one process per case and seed (as compare --seeds --jobs)")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", o->quiet, "no progress lines from the triaxial runs");
  cmd->add_option("--out,-o", o->out_dir, "output folder (index.html and one folder per section)")->capture_default_str();
  cmd->callback([o] {
    o->executable = std::filesystem::read_symlink("/proc/self/exe");
    const auto index = report::run_report(*o, [](const std::string& line) {
      std::printf("report: %s\n", line.c_str());
      std::fflush(stdout);
    });
    std::printf("report: wrote %s\n", std::filesystem::absolute(index).c_str());
  });
}

}  // namespace flexmem::apps
