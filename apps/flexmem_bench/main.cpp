// flexmem-bench: the peer benchmark workloads of `flexmem bench` (W1 lattice, W2 settle) in a
// program that links only the DEM engine and the particle-file reader. The flexmem command
// loads gmsh, OpenCASCADE, HDF5 and CHOLMOD at start-up (~57 MB resident, ~0.3 s per start),
// which the whole-process time and peak memory of a DEM workload should not carry.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "apps/commands.hpp"
#include "apps/wait_policy.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  flexmem::apps::apply_wait_policy(argv);
  CLI::App app{"flexmem-bench: DEM peer benchmark workload W1 (lattice) or W2 (settle), as `flexmem bench`"};
  app.set_version_flag("--version", std::string("flexmem-bench ") + FLEXMEM_VERSION);
  flexmem::apps::add_bench_options(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "flexmem-bench: usage error: " << e.what() << " (see 'flexmem-bench --help')\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "flexmem-bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
