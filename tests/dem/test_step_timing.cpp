// The step-time breakdown is bookkeeping: its parts never sum to more than the wall time a
// stopwatch outside the steps sees, every phase the step ran is counted, and the shares it
// prints are those parts over the whole.
#include <catch2/catch.hpp>

#include <chrono>
#include <string>

#include "dem/step_timing.hpp"
#include "tests/support/dem_engine_fixtures.hpp"
#include "tests/support/membrane_specimen.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

TEST_CASE("step timing: the phases of a bonded membrane's steps sum to at most the steps' wall time", "[dem][timing]") {
  MembraneSpecimen m = make_membrane_specimen(1, 2e-4);
  double pushed = 0.0;  // a contributor that does a little work, so it has a share to report
  const ForceRegistration reg = m.sys.add_force_contributor("push", [&](Particles& p, double) {
    for (int i = 0; i < p.size(); ++i) pushed += p.position[i].squaredNorm();
  });
  const double dt = 0.3 * m.sys.critical_time_step();
  m.sys.step(dt);  // the first step evaluates the initial forces
  m.sys.reset_step_timing();
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < 50; ++s) m.sys.step(dt);
  const double outside = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StepTiming t = m.sys.step_timing();
  CHECK(t.steps == 50);
  REQUIRE(t.contributors.size() == 1);
  CHECK(t.contributors[0].first == "push");
  const double parts[] = {t.kick_drift, t.neighbour_lists, t.pairs,           t.lattice_pairs,
                          t.walls_and_loads, t.bonds,       t.second_kick, t.contributors[0].second};
  double sum = 0.0;
  for (double p : parts) {
    CHECK(p >= 0.0);
    sum += p;
  }
  CHECK(sum <= outside);
  // The membrane's bonds, its balls' pairs, the spheres' pairs and the contributor all ran.
  CHECK(t.bonds > 0.0);
  CHECK(t.lattice_pairs > 0.0);
  CHECK(t.pairs > 0.0);
  CHECK(t.contributors[0].second > 0.0);
  m.sys.reset_step_timing();
  CHECK(m.sys.step_timing().steps == 0);
  CHECK(m.sys.step_timing().contributors.at(0).second == 0.0);
}

TEST_CASE("step timing: the description gives each part's share of the whole, largest first", "[dem][timing]") {
  StepTiming t;
  t.steps = 10;
  t.bonds = 0.5;
  t.pairs = 0.25;
  t.kick_drift = 0.004;  // 0.4 %: rounds to 0, left out
  t.contributors = {{"membrane contacts", 0.13}};
  // 0.5 + 0.25 + 0.004 + 0.13 = 0.884 s of 1 s timed: other 0.116 s = 12 %.
  CHECK(describe_step_timing(t, 1.0) == "bonds 50 %, pairs 25 %, membrane contacts 13 %, other 12 %");
  CHECK(describe_step_timing(StepTiming{}, 1.0).empty());  // no steps
}
