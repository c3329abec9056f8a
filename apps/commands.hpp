#pragma once
// Each subcommand lives in its own apps/command_<name>.cpp and registers itself here.
// A command's callback parses nothing itself: it calls library code and throws
// flexmem::Error on failure (main maps that to exit code 1).
#include <CLI/CLI.hpp>

namespace flexmem::apps {

void add_mesh_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_bench_options(CLI::App* command);  // the bench workload's arguments, also of flexmem-bench
void add_stiffness_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_convergence_command(CLI::App& app);
void add_triaxial_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_ensemble_command(CLI::App& app);
void add_sweep_command(CLI::App& app);

}  // namespace flexmem::apps
