// `flexmem triaxial`: the drained triaxial test with a bonded-ball membrane or a rigid wall.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/commands.hpp"
#include "io/plot_script.hpp"
#include "triaxial/triaxial.hpp"
#include "triaxial/case.hpp"
#include "core/error.hpp"

namespace flexmem::apps {
namespace {

struct TriaxialCommandOptions {
  std::string case_file;
  std::string out = "triaxial-out";
  std::string resume;
  bool quick = false, print_case = false, no_plots = false, quiet = false;
  long long stop_after_steps = -1;
  int threads = -1;
};

void make_figures(const std::filesystem::path& dir) {
  try {
    io::run_plot_script("plot_triaxial.py", {dir.string()});
    std::printf("figures: PNGs written to %s\n", dir.c_str());
  } catch (const Error& e) {
    std::printf("figures: %s\n", e.what());  // the run's data is complete without them
  }
}

void print_summary(const triaxial::TriaxialSummary& s, const std::filesystem::path& dir) {
  if (!s.finished) {
    // Exit code 1 so scripts notice; everything is kept for --resume.
    throw Error("interrupted in stage " + s.stage + " at step " + std::to_string(s.steps) +
                "; continue with: flexmem triaxial --resume " + dir.string());
  }
  std::printf("triaxial run finished: %s\n", dir.c_str());
  std::printf("  particles %lld, membrane balls or nodes %lld, steps %lld, time step %.4g s\n", static_cast<long long>(s.particles),
              static_cast<long long>(s.membrane_balls), static_cast<long long>(s.steps), s.time_step);
  std::printf("  consolidated porosity %.4f, coordination number %.3f\n", s.consolidated_porosity, s.consolidated_coordination);
  std::printf("  final axial strain %.2f %%, q %.2f kPa (peak %.2f kPa), volumetric strain %.3f %%\n", 100 * s.final_axial_strain,
              s.final_q / 1e3, s.peak_q / 1e3, 100 * s.final_volumetric_strain);
  std::printf("  wall time %.1f s, %.3g particle-steps/s\n", s.wall_seconds, s.particle_steps_per_second);
}

void run(const TriaxialCommandOptions& o) {
  triaxial::TriaxialOptions options;
  options.quiet = o.quiet;
  options.stop_after_steps = o.stop_after_steps;
  if (!o.resume.empty()) {
    if (!o.case_file.empty() || o.quick) throw Error("--resume continues a run as it was started: give no CASE.toml or --quick with it");
    const auto summary = triaxial::resume_triaxial(o.resume, options);
    print_summary(summary, o.resume);
    if (summary.finished && !o.no_plots) make_figures(o.resume);
    return;
  }
  triaxial::TriaxialCase c = o.case_file.empty() ? triaxial::default_triaxial_case() : triaxial::read_triaxial_case(o.case_file);
  if (o.quick) c = triaxial::quick_variant(c);
  if (o.threads >= 0) c.run.threads = o.threads;  // results do not depend on it
  triaxial::validate(c);
  if (o.print_case) {
    std::fputs(triaxial::to_toml(c).c_str(), stdout);
    return;
  }
  options.out_dir = o.out;
  const auto summary = triaxial::run_triaxial(c, options);
  print_summary(summary, o.out);
  if (summary.finished && !o.no_plots) make_figures(o.out);
}

}  // namespace

void add_triaxial_command(CLI::App& app) {
  auto o = std::make_shared<TriaxialCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "triaxial",
      "Drained DEM triaxial test with a bonded-ball membrane, an FEM membrane or a rigid wall (paper §5-§8); with no\n"
      "CASE.toml the"
      " built-in default case (T1, ball membrane, small specimen). Keys: cases/README.md.");
  cmd->add_option("case", o->case_file, "TOML case file (cases/*.toml)")->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", o->out, "output folder (history.csv, triaxial.h5, triaxial.xdmf, checkpoint.h5, PNGs)")
      ->capture_default_str();
  cmd->add_flag("--quick", o->quick, "small fast version: ~150 particles, to at most 3 % axial strain");
  cmd->add_option("--resume", o->resume, "continue the interrupted run in this folder")->check(CLI::ExistingDirectory);
  cmd->add_flag("--print-case", o->print_case, "print the resolved case (every key) as TOML and exit");
  cmd->add_flag("--no-plots", o->no_plots, "do not run scripts/plot_triaxial.py at the end");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress lines");
  cmd->add_option("--threads", o->threads, "OpenMP threads (overrides run.threads; 0 = all)")->check(CLI::Range(0, 1024));
  cmd->add_option("--stop-after-steps", o->stop_after_steps, "testing: checkpoint and stop after this many steps")
      ->group("");  // hidden
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
