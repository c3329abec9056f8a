// `flexmem sweep`: writes a Snakemake workflow over case-key values and seeds.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apps/commands.hpp"
#include "triaxial/compare_ensemble.hpp"
#include "triaxial/sweep_workflow.hpp"

namespace flexmem::apps {
namespace {

struct SweepCommandOptions {
  std::string case_file, seeds, out;
  std::vector<std::string> set, vary;
  bool quick = false;
};

void run(const SweepCommandOptions& o) {
  triaxial::SweepOptions options;
  options.case_file = o.case_file;
  options.set = o.set;
  for (const std::string& v : o.vary) options.vary.push_back(triaxial::parse_sweep_axis(v));
  if (!o.seeds.empty()) options.seeds = triaxial::parse_seed_list(o.seeds);
  options.quick = o.quick;
  options.out_dir = o.out;
  options.executable = std::filesystem::read_symlink("/proc/self/exe");
  const auto runs = triaxial::write_sweep_workflow(options);
  std::printf("sweep of %zu runs written to %s/Snakefile; run it with\n  cd %s && snakemake --cores 4\n", runs.size(),
              o.out.c_str(), o.out.c_str());
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Study over case keys as a Snakemake workflow: DIR/Snakefile runs `flexmem triaxial CASE --set key=value` for every\n"
      "combination of the --vary values and every seed, then `flexmem ensemble` (mean and standard error per value).\n"
      "Run it with `snakemake --cores N` in DIR, or on SLURM with Snakemake's cluster options.");
  cmd->add_option("case", o->case_file, "TOML case file (cases/*.toml); default: the built-in case")->check(CLI::ExistingFile);
  cmd->add_option("--vary", o->vary, "key=v1,v2,...: the values of one case key (repeatable: every combination)")
      ->take_all()
      ->allow_extra_args(false)
      ->required();
  cmd->add_option("--set", o->set, "override one case key in every run (repeatable)")->take_all()->allow_extra_args(false);
  cmd->add_option("--seeds", o->seeds, "seeds of every value: 1-8, 1,4,9 (default: the case's run.seed)");
  cmd->add_flag("--quick", o->quick, "every run in its --quick variant");
  cmd->add_option("--out,-o", o->out, "folder of the workflow (Snakefile, ensemble_runs.csv, runs/)")->required();
  cmd->callback([o] { run(*o); });
}

}  // namespace flexmem::apps
