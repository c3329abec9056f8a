#pragma once
// Where the DEM step's wall time goes, phase by phase (as LAMMPS prints its Pair / Bond / Neigh
// breakdown): two clock reads per phase and step, nothing that changes a result.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace flexmem::dem {

struct StepTiming {  // s, summed over the steps since the last reset
  double kick_drift = 0.0;       // first half kick and drift, displacement check
  double neighbour_lists = 0.0;  // list builds, and the forces evaluated anew after a change from outside
  double pairs = 0.0;            // bulk pair contacts
  double lattice_pairs = 0.0;    // pairs with a membrane ball
  double walls_and_loads = 0.0;  // wall contacts, gravity, external loads, wall-load sums
  double bonds = 0.0;
  double implicit_dashpots = 0.0;  // the dashpot correction (DemConfig::implicit_dashpots)
  double second_kick = 0.0;      // second half kick (fused into walls_and_loads without bonds or contributors)
  std::vector<std::pair<std::string, double>> contributors;  // per force contributor, in call order
  int steps = 0;
};

// "bonds 43 %, membrane lattice pairs 17 %, ..., other 5 %": each phase that took time as a share
// of `step_seconds` (the whole step as timed outside the DEM), largest first; "other" is what the
// DEM does not time (a boundary's own integration, servo, bookkeeping). Empty without steps.
std::string describe_step_timing(const StepTiming& t, double step_seconds);

// Adds the time since the previous lap (or its construction) to a slot.
class PhaseClock {
 public:
  PhaseClock() : last_(std::chrono::steady_clock::now()) {}
  void lap(double& slot) {
    const auto now = std::chrono::steady_clock::now();
    slot += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_;
};

}  // namespace flexmem::dem
