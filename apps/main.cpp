// flexmem command line: parse, dispatch, map failures to exit codes
// (0 ok, 1 runtime error, 2 usage error).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "apps/commands.hpp"
#include "apps/wait_policy.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  flexmem::apps::apply_wait_policy(argv);
  CLI::App app{
      "flexmem: DEM triaxial tests with a flexible membrane (bonded-ball, FEM or rigid wall),\n"
      "verification against analytical solutions and radius-ratio convergence studies."};
  app.set_version_flag("--version", std::string("flexmem ") + FLEXMEM_VERSION);
  app.require_subcommand(1);
  flexmem::apps::add_mesh_command(app);
  flexmem::apps::add_bench_command(app);
  flexmem::apps::add_stiffness_command(app);
  flexmem::apps::add_verify_command(app);
  flexmem::apps::add_convergence_command(app);
  flexmem::apps::add_triaxial_command(app);
  flexmem::apps::add_compare_command(app);
  flexmem::apps::add_report_command(app);
  flexmem::apps::add_ensemble_command(app);
  flexmem::apps::add_sweep_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "flexmem: usage error: " << e.what() << " (see 'flexmem --help')\n";
    return 2;
  } catch (const flexmem::Error& e) {
    std::cerr << "flexmem: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "flexmem: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
