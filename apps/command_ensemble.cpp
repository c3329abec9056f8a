// `flexmem ensemble`: mean and standard error over finished runs listed in a CSV (the final rule of a sweep).
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "triaxial/ensemble_statistics.hpp"

namespace flexmem::apps {
namespace {

struct EnsembleCommandOptions {
  std::string runs, out;
  bool no_plots = false;
};

void run(const EnsembleCommandOptions& o) {
  const auto members = triaxial::read_ensemble_runs(o.runs);
  const std::string figures = triaxial::write_ensemble_statistics(members, o.out, !o.no_plots);
  std::printf("ensemble of %zu runs: %s/ensemble.csv, %s/ensemble_differences.csv\n", members.size(), o.out.c_str(), o.out.c_str());
  if (!figures.empty()) std::printf("%s\n", figures.c_str());
}

}  // namespace

void add_ensemble_command(CLI::App& app) {
  auto o = std::make_shared<EnsembleCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ensemble",
      "Mean and standard error per group over finished triaxial runs, on a common axial-strain grid, and the differences\n"
      "between groups paired by seed: DIR/ensemble.csv, DIR/ensemble_differences.csv, DIR/ensemble_*.png.");
  cmd->add_option("runs", o->runs, "CSV with columns group,seed,run_dir (run_dir relative to the CSV's folder)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", o->out, "output folder")->required();
  cmd->add_flag("--no-plots", o->no_plots, "do not draw the figures (scripts/plot_ensemble.py)");
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
