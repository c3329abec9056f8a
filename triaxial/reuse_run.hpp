#pragma once
// Reusing a run folder: a finished run of the same case is kept as it is, an interrupted one
// continues from its checkpoint, and a folder holding another case is never overwritten
// (`flexmem triaxial --reuse`, the jobs of a sweep workflow, the boundaries of compare).
#include <filesystem>
#include <string>

#include "triaxial/case.hpp"
#include "triaxial/triaxial.hpp"

namespace flexmem::triaxial {

// Throws flexmem::Error naming `dir` and the first differing key unless `stored_toml` (a run's
// /record/case) is the case `wanted`, compared on their run_identity (case.hpp).
void require_same_case(const std::string& stored_toml, const TriaxialCase& wanted, const std::filesystem::path& dir);

// The case a run folder's checkpoint was run with.
TriaxialCase stored_case(const std::filesystem::path& dir);

// options.out_dir without a checkpoint: a fresh run. With a checkpoint of case `c`: read back if
// finished (summary.reused, nothing runs), resumed otherwise. With one of a case that `c` extends
// (case.hpp: extends_case): carried on to c's final strain. With another case's: an error.
TriaxialSummary run_or_reuse_triaxial(const TriaxialCase& c, const TriaxialOptions& options);

}  // namespace flexmem::triaxial
