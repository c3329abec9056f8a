// `flexmem triaxial`: the drained triaxial test with a bonded-ball membrane or a rigid wall.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/case_options.hpp"
#include "apps/commands.hpp"
#include "triaxial/reuse_run.hpp"
#include "triaxial/triaxial.hpp"
#include "core/error.hpp"

namespace flexmem::apps {
namespace {

struct TriaxialCommandOptions : CaseOptions {
  TriaxialCommandOptions() { out = "triaxial-out"; }
  std::string resume;
  bool print_case = false, reuse = false;
  long long stop_after_steps = -1;
};

void make_figures(const std::filesystem::path& dir) { draw_figures({dir.string()}, "PNGs written to " + dir.string()); }

void print_summary(const triaxial::TriaxialSummary& s, const std::filesystem::path& dir) {
  if (!s.finished) {
    // Exit code 1 so scripts notice; everything is kept for --resume.
    throw Error("interrupted in stage " + s.stage + " at step " + std::to_string(s.steps) +
                "; continue with: flexmem triaxial --resume " + dir.string());
  }
  if (s.reused) {
    std::printf("triaxial run already finished in %s (same case): nothing run\n", dir.c_str());
    return;
  }
  std::printf("triaxial run finished: %s\n", dir.c_str());
  std::printf("  particles %lld, membrane balls or nodes %lld, steps %lld, time step %.4g s\n", static_cast<long long>(s.particles),
              static_cast<long long>(s.membrane_balls), static_cast<long long>(s.steps), s.time_step);
  std::printf("  consolidated porosity %.4f, coordination number %.3f\n", s.consolidated_porosity, s.consolidated_coordination);
  std::printf("  final axial strain %.2f %%, q %.2f kPa (peak %.2f kPa), volumetric strain %.3f %%\n", 100 * s.final_axial_strain,
              s.final_q / 1e3, s.peak_q / 1e3, 100 * s.final_volumetric_strain);
  std::printf("  wall time %.1f s (the run over all its segments %.1f s), %.3g particle-steps/s\n", s.wall_seconds, s.run_wall_seconds,
              s.particle_steps_per_second);
}

void run(const TriaxialCommandOptions& o) {
  triaxial::TriaxialOptions options;
  options.quiet = o.quiet;
  options.stop_after_steps = o.stop_after_steps;
  if (!o.resume.empty()) {
    options.threads = o.threads;
    if (!o.case_file.empty() || o.quick || !o.set.empty())
      throw Error("--resume continues a run as it was started: give no CASE.toml, --set or --quick with it");
    const auto summary = triaxial::resume_triaxial(o.resume, options);
    print_summary(summary, o.resume);
    if (summary.finished && !o.no_plots) make_figures(o.resume);
    return;
  }
  const triaxial::TriaxialCase c = load_case(o);
  triaxial::validate(c);
  if (o.print_case) {
    std::fputs(triaxial::to_toml(c).c_str(), stdout);
    return;
  }
  options.out_dir = o.out;
  const auto summary = o.reuse ? triaxial::run_or_reuse_triaxial(c, options) : triaxial::run_triaxial(c, options);
  print_summary(summary, o.out);
  if (summary.finished && !summary.reused && !o.no_plots) make_figures(o.out);
}

}  // namespace

void add_triaxial_command(CLI::App& app) {
  auto o = std::make_shared<TriaxialCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "triaxial",
      "Drained DEM triaxial test with a bonded-ball membrane, an FEM membrane or a rigid wall (paper §5-§8); with no\n"
      "CASE.toml the"
      " built-in default case (T1, ball membrane, small specimen). Keys: cases/README.md.");
  add_case_options(*cmd, *o, "TOML case file (cases/*.toml)", "output folder (history.csv, triaxial.h5, triaxial.xdmf, checkpoint.h5, PNGs)");
  cmd->add_option("--resume", o->resume, "continue the interrupted run in this folder")->check(CLI::ExistingDirectory);
  cmd->add_flag("--reuse", o->reuse,
                "keep a finished run of the same case in --out (nothing runs), continue an interrupted one, carry one of the same "
                "case to a larger test.final_axial_strain on from where it stopped; a run of another case there is an error "
                "(default: a fresh run replaces it)");
  cmd->add_flag("--print-case", o->print_case, "print the resolved case (every key) as TOML and exit");
  cmd->add_option("--stop-after-steps", o->stop_after_steps, "testing: checkpoint and stop after this many steps")
      ->group("");  // hidden
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
