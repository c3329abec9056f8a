#include "triaxial/triaxial.hpp"

#include <filesystem>

#include "triaxial/checkpoint.hpp"
#include "triaxial/run.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

TriaxialSummary run_triaxial(const TriaxialCase& c, const TriaxialOptions& options) {
  TriaxialRun run(c, options);
  return run.execute();
}

TriaxialSummary continue_consolidated(const std::filesystem::path& consolidated_dir, const TriaxialCase& c,
                                      const TriaxialOptions& options) {
  const std::filesystem::path file = consolidated_dir / checkpoint_file_name;
  if (!std::filesystem::exists(file)) throw Error("no " + file.string() + ": consolidate first (TriaxialOptions::stop_when_consolidated)");
  TriaxialCheckpoint cp = read_triaxial_checkpoint(file);
  const TriaxialCase consolidated = parse_triaxial_case(cp.record.case_toml, file.string() + ":/record/case");
  // Everything up to the end of consolidation must be the same case, or the specimen is not the one asked for.
  // No boundary: the keys of one boundary's model (read when it is installed, after consolidation) drop out.
  TriaxialCase a = boundary_case(consolidated, ""), b = boundary_case(c, "");
  for (TriaxialCase* x : {&a, &b}) {
    x->run.name.clear();
    x->run.threads = 0;
  }
  if (to_toml(a) != to_toml(b))
    throw Error("the case differs from the one consolidated in " + consolidated_dir.string() + " in more than run.name, run.threads, test.boundary and its model's keys (membrane.bending, membrane.self_contact)");
  TriaxialRun run(std::move(cp), c, options);
  return run.execute();
}

TriaxialSummary resume_triaxial(const std::filesystem::path& dir, const TriaxialOptions& options) {
  if (!std::filesystem::exists(dir / checkpoint_file_name)) {
    throw Error("--resume " + dir.string() + ": no " + std::string(checkpoint_file_name) + " there (was it a flexmem triaxial output folder?)");
  }
  TriaxialRun run(dir, options);
  return run.execute();
}

TriaxialSummary extend_triaxial(const std::filesystem::path& dir, const TriaxialCase& longer, const TriaxialOptions& options) {
  if (!std::filesystem::exists(dir / checkpoint_file_name)) throw Error("no " + (dir / checkpoint_file_name).string() + " to extend");
  TriaxialRun run(dir, longer, options);
  return run.execute();
}

}  // namespace flexmem::triaxial
