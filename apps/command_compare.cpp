// `flexmem compare`: rigid, ball and FEM boundaries on one consolidated specimen.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "apps/case_options.hpp"
#include "apps/commands.hpp"
#include "triaxial/compare.hpp"
#include "triaxial/compare_ensemble.hpp"
#include "core/error.hpp"

namespace flexmem::apps {
namespace {

struct CompareCommandOptions : CaseOptions {
  CompareCommandOptions() { out = "compare-out"; }
  std::string boundaries = "rigid,ball,fem";
  std::string seeds;
  int jobs = not_given;
  static constexpr int not_given = -1000000;
};

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void run_seeds(const CompareCommandOptions& o, const triaxial::TriaxialCase& c) {
  triaxial::CompareEnsembleOptions options;
  options.out_dir = o.out;
  options.boundaries = split_list(o.boundaries);
  options.seeds = triaxial::parse_seed_list(o.seeds);
  options.jobs = o.jobs == CompareCommandOptions::not_given ? 1 : o.jobs;
  options.threads = o.threads;
  options.plot = !o.no_plots;
  options.quiet = o.quiet;
  options.executable = std::filesystem::read_symlink("/proc/self/exe");
  const auto r = triaxial::run_compare_ensemble(c, options);
  std::printf("ensemble of %zu seeds (%zu reused, %zu run now): %s/ensemble.csv, %s/ensemble_differences.csv\n",
              options.seeds.size(), r.reused.size(), r.ran.size(), o.out.c_str(), o.out.c_str());
  if (!r.figures.empty()) std::printf("%s\n", r.figures.c_str());
}

void run(const CompareCommandOptions& o) {
  if (o.seeds.empty() && o.jobs != CompareCommandOptions::not_given) throw Error("--jobs " + std::to_string(o.jobs) + " runs seeds in parallel: give --seeds with it");
  triaxial::check_boundary_list(split_list(o.boundaries));
  const triaxial::TriaxialCase c = load_case(o, split_list(o.boundaries));
  if (!o.seeds.empty()) {
    run_seeds(o, c);
    return;
  }
  triaxial::CompareOptions options;
  options.out_dir = o.out;
  options.boundaries = split_list(o.boundaries);
  options.quiet = o.quiet;
  const auto rows = triaxial::run_comparison(c, options);
  std::printf("comparison on one consolidated specimen: %s/compare.csv\n", o.out.c_str());
  std::printf("  %-6s %10s %8s %10s %10s %10s %8s\n", "", "peak q", "at eps_a", "q final", "eps_v fin", "barrel", "a@peak");
  for (const auto& r : rows) {
    const auto& m = r.measures;
    std::printf("  %-6s %7.2f kPa %6.2f %% %6.2f kPa %8.3f %% %8.2f %% %8.3f\n", r.boundary.c_str(), m.peak_q / 1e3,
                100 * m.axial_strain_at_peak, m.final_q / 1e3, 100 * m.final_volumetric_strain, 100 * m.max_barrelling,
                m.anisotropy_at_peak);
  }
  if (o.no_plots) return;
  std::vector<std::string> args{"--overlay"};
  for (const auto& r : rows) args.push_back(r.run_dir.string());
  args.push_back("--out");
  args.push_back(o.out);
  draw_figures(args, "overlay PNGs written to " + o.out);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Triaxial test with several lateral boundaries on one consolidated specimen (consolidated once, each boundary\n"
      "continues from that checkpoint); writes DIR/compare.csv and overlay figures. Run it again to continue after an\n"
      "interruption.");
  add_case_options(*cmd, *o, "TOML case file (cases/*.toml); its test.boundary is ignored",
                   "output folder: consolidated/, one folder per boundary, compare.csv, overlay PNGs");
  cmd->add_option("--boundaries", o->boundaries, "comma-separated list of rigid, ball, fem")->capture_default_str();
  cmd->add_option("--seeds", o->seeds,
                  "run every seed (1-8, 1,4,9), one process each, into DIR/seed-<n>/, and write the mean and standard error "
                  "per boundary (DIR/ensemble.csv, ensemble_differences.csv, ensemble_*.png)");
  cmd->add_option("--jobs,-j", o->jobs, "with --seeds: seeds run at a time (default 1; --threads then applies to each)");
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
