#pragma once
// The drained triaxial test (paper §5.1) with a bonded-ball membrane, an FEM
// membrane on the same mesh or a servo-controlled rigid cylinder as the lateral boundary
// (triaxial/boundaries/, behind triaxial/lateral_boundary.hpp):
//   generate   spheres placed at reduced size in the rigid cylinder, radii grown to full size
//   consolidate servo platens and cylinder to sigma_3 (stress tolerance + unbalanced force)
//   consolidated checkpoint of the specimen; the boundary is chosen from here on
//   install    (ball) lateral wall off, hex membrane at R_wall + gap r beyond the platens,
//              Eq. 25 bonds on mesh edges, membrane fixed, specimen settles; (fem) SVK
//              membrane with its contact surface at the wall radius, fixed, specimen settles
//   release    (ball, fem) Eq. 27 follower pressure on, membrane between the platens released,
//              bands beyond the platens clamped, settle
//   shear      platens (and clamped bands) move towards each other at constant speed to the
//              final axial strain; the rigid variant keeps its cylinder servo at sigma_3
// Measurements at every output.strain_interval, history.csv flushed row by row, triaxial.h5 +
// triaxial.xdmf, periodic and SIGINT/SIGTERM checkpoints (checkpoint.h5), --resume.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "triaxial/case.hpp"
#include "triaxial/output.hpp"
#include "triaxial/thread_count.hpp"

namespace flexmem::triaxial {

struct TriaxialOptions {
  std::filesystem::path out_dir = "triaxial-out";
  bool quiet = false;                  // no progress lines
  // Testing aid: write a checkpoint and stop (as on SIGINT) once this many steps have run in
  // this process (< 0: never).
  std::int64_t stop_after_steps = -1;
  // Stop (checkpointed, finished = false, stage "consolidated") once the specimen is consolidated,
  // so several boundaries can continue from it (continue_consolidated).
  bool stop_when_consolidated = false;
  // With run.threads = 0: how the thread count is tried (triaxial/thread_count.hpp).
  ThreadTrialSettings thread_trials;
  // >= 0: the thread count of a resumed run (run.threads as recorded otherwise).
  int threads = -1;
};

struct TriaxialSummary {
  bool finished = false;     // false: interrupted, resumable
  bool reused = false;       // a finished run read back, nothing ran (run_or_reuse_triaxial)
  std::string stage;         // where it stopped
  std::int64_t steps = 0;    // total DEM steps
  std::int64_t particles = 0, membrane_balls = 0;
  double time_step = 0.0;    // s (shearing)
  double wall_seconds = 0.0; // this process
  double run_wall_seconds = 0.0;  // the run's over all its segments (a reused run: as stored in its checkpoint)
  double particle_steps_per_second = 0.0;
  double consolidated_porosity = 0.0, consolidated_coordination = 0.0;
  double final_axial_strain = 0.0, final_q = 0.0, peak_q = 0.0, final_volumetric_strain = 0.0;
  std::vector<std::string> notes;
};

// Runs a case from the start into options.out_dir (created; an existing run there is replaced).
TriaxialSummary run_triaxial(const TriaxialCase& c, const TriaxialOptions& options);

// Continues from the consolidated specimen in `consolidated_dir` (a run stopped by
// stop_when_consolidated) with case `c`, which may differ from that run's only in run.name,
// run.threads and test.boundary; writes a new run into options.out_dir.
TriaxialSummary continue_consolidated(const std::filesystem::path& consolidated_dir, const TriaxialCase& c,
                                      const TriaxialOptions& options);

// Continues the run whose checkpoint is in `dir` (options.out_dir is ignored: output stays in dir).
TriaxialSummary resume_triaxial(const std::filesystem::path& dir, const TriaxialOptions& options);

// The run in `dir` (finished or not) carried on to `longer`'s final axial strain; `longer` must extend the
// stored case (case.hpp: extends_case). The history continues as if the run had gone there at once.
TriaxialSummary extend_triaxial(const std::filesystem::path& dir, const TriaxialCase& longer, const TriaxialOptions& options);

}  // namespace flexmem::triaxial
