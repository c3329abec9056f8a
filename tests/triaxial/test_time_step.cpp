// The time step while the stable estimate falls: a loose specimen gains contacts as it is
// consolidated, the estimate drops between history rows, and the run lowers the step at the
// next neighbour-list rebuild instead of running into the engine's own check.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "dem/system.hpp"
#include "tests/support/files.hpp"
#include "tests/support/tiny_case.hpp"
#include "triaxial/case.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/triaxial.hpp"

using namespace flexmem::triaxial;
using flexmem::testing::fresh_dir;
using flexmem::testing::quiet;
using flexmem::testing::tiny_case;

namespace {

// The tiny rigid case made loose: ~145 spheres at porosity 0.7, rows only every 20000 steps of
// consolidation, the step 0.88 x the estimate at full size. The estimate falls by more than 12 %
// before the second row, so the engine would reject the step there. No contact dashpots
// (damping_ratio 0.5 makes steps above ~0.6 x the estimate unstable); Cundall damping instead.
TriaxialCase loose_case() {
  TriaxialCase c = tiny_case("rigid");
  c.run.name = "loose";
  c.run.timestep_fraction = 0.88;
  c.specimen.porosity = 0.7;
  c.specimen.damping_ratio = 0.0;
  c.specimen.local_damping = 0.3;
  c.consolidation.check_interval = 20000;
  return c;
}

}  // namespace

TEST_CASE("time step: lowered between history rows as contacts form, the run goes on", "[triaxial_run][time_step]") {
  const TriaxialCase c = loose_case();
  const auto dir = fresh_dir("time-step-loose");
  const TriaxialSummary s = run_triaxial(c, quiet(dir));
  REQUIRE(s.finished);

  // Consolidation rows are at steps growth_steps + k check_interval; a lowering at another step
  // happened between rows, at a neighbour-list rebuild.
  std::int64_t lowered_at = -1;
  for (const std::string& n : s.notes) {
    if (n.rfind("time step lowered to ", 0) != 0) continue;
    lowered_at = std::stoll(n.substr(n.find(" at step ") + 9));
    break;
  }
  REQUIRE(lowered_at > c.consolidation.growth_steps);
  CHECK((lowered_at - c.consolidation.growth_steps) % c.consolidation.check_interval != 0);

  // The last step keeps its margin to the engine's own estimate of the final state.
  const TriaxialCheckpoint cp = read_triaxial_checkpoint(dir / checkpoint_file_name);
  flexmem::dem::DemSystem end(cp.dem);
  CHECK(s.time_step <= 0.9 * end.critical_time_step());
}

TEST_CASE("time step: a fixed run.timestep that the falling estimate overtakes stops naming the key", "[triaxial_run][time_step]") {
  TriaxialCase c = loose_case();
  c.run.timestep = 1.9e-6;  // s, 0.79 x the estimate at full size, above 0.9 x it once contacts formed
  try {
    run_triaxial(c, quiet(fresh_dir("time-step-fixed")));
    FAIL("no error");
  } catch (const flexmem::Error& e) {
    CHECK_THAT(e.what(), Catch::Contains("run.timestep = 1.9e-06 s is above the stable limit") &&
                             Catch::Contains("stage consolidate"));
  }
}
