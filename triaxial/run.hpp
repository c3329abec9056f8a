#pragma once
// The triaxial driver behind triaxial/triaxial.hpp: one object per run, its stages in
//   run.cpp              construction, the stage loop, restore, checkpoints, progress, summary
//   time_step.cpp        one step (at the automatic thread count, thread_count.hpp), the time step's choice and its guard
//   specimen_stages.cpp  generation, radius expansion, servo consolidation, installing the boundary
//   settle_stages.cpp    install and release: the specimen settles inside the new boundary
//   shear_stage.cpp      shearing at constant platen speed
//   measurements.cpp     history rows, contacts, snapshots, the escape check
// Whatever depends on the lateral boundary goes through LateralBoundary (lateral_boundary.hpp).
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/lateral_boundary.hpp"
#include "triaxial/membrane_profile.hpp"
#include "triaxial/output.hpp"
#include "triaxial/run_detail.hpp"
#include "triaxial/thread_count.hpp"
#include "triaxial/triaxial.hpp"

namespace flexmem::triaxial {

class TriaxialRun {
 public:
  // A fresh run of `c` into o.out_dir.
  TriaxialRun(const TriaxialCase& c, const TriaxialOptions& o);
  // The run whose checkpoint is in `dir`, continued there.
  TriaxialRun(const std::filesystem::path& dir, const TriaxialOptions& o);
  // A new run in o.out_dir that starts from a consolidated specimen with another boundary.
  TriaxialRun(TriaxialCheckpoint cp, const TriaxialCase& c, const TriaxialOptions& o);
  // The run whose checkpoint is in `dir`, carried on there to the final strain of `longer` (extends_case).
  TriaxialRun(const std::filesystem::path& dir, const TriaxialCase& longer, const TriaxialOptions& o);
  TriaxialRun(const TriaxialRun&) = delete;  // the boundary's notes point back here
  TriaxialRun& operator=(const TriaxialRun&) = delete;

  // Runs the stages to the end or to an interruption (then checkpointed and resumable).
  TriaxialSummary execute();

 private:
  using Clock = triaxial_detail::Clock;
  using Vec3 = dem::Vec3;

  // ------------------------------------------------------------------ run loop (run.cpp)
  void restore(TriaxialCheckpoint cp);
  BoundaryContext boundary_context();
  void start_stage(TriaxialStage s);

  // ------------------------------------------------------------------ time step (time_step.cpp)
  void advance();  // one step of the specimen and its boundary
  // Time step = fraction x the critical estimate (or the fixed run.timestep, checked).
  void choose_time_step(const std::string& why);
  // The engine rejects a step above its estimate, which can fall as contacts form: keep a margin.
  void guard_time_step();

  // ------------------------------------------------------------------ specimen (specimen_stages.cpp)
  void start_fresh();
  dem::LinearContactParams specimen_contact(double friction) const;
  dem::LinearContactParams wall_contact(double friction) const;
  void set_specimen_friction(double friction) { sys_->set_contact(st_.cell.mat_specimen, st_.cell.mat_specimen, specimen_contact(friction)); }
  bool generate();
  void set_growth(double fraction);
  void begin_consolidation();
  dem::Servo servo() const;
  bool consolidate();
  // The consolidated specimen (checkpointed) gets its lateral boundary for the rest of the test.
  bool start_boundary();

  // ------------------------------------------------------------------ settle (settle_stages.cpp)
  // install: the boundary as installed, the specimen settles. release: the boundary released
  // (pressure on), the platens' servo brings sigma_1 to sigma_3, settle.
  bool settle();
  struct SettleState {
    bool converged = false;
    std::string text;  // every criterion with its value and target, for the notes
  };
  SettleState settle_state(const HistoryRow& row, bool release) const;

  // ------------------------------------------------------------------ shear (shear_stage.cpp)
  void begin_shear();
  bool shear();

  // ------------------------------------------------------------------ measurements (measurements.cpp)
  struct ContactSets {  // specimen-specimen contacts
    std::vector<Vec3> normals;
    std::vector<double> normal_forces;
    std::vector<std::array<int, 2>> pairs;
  };
  ContactSets contact_sets(const std::vector<dem::ContactView>& contacts) const;  // specimen-specimen only
  HistoryRow measure();
  // Area of sigma_1 (the lab's correction while shearing, the cell's before), m^2; see measurements.cpp.
  double lab_area(double volume, double height) const;
  double cell_area() const;  // pi R_cell^2, m^2
  // The specimen's radical Voronoi cells in the boundary, core = default_core_region of the case's
  // specimen radius; total and porosity NaN (and a note, once) where they cannot be made.
  VoronoiVolume voronoi_cells();
  triaxial::MembraneProfile profile(const std::vector<Vec3>& membrane) const;
  Snapshot take_snapshot(double strain) const;
  // A specimen particle outside the boundary (or platens) means the boundary failed: stop.
  void check_escape();

  double bottom_z() const { return triaxial::bottom_z(*sys_, st_.cell); }
  double top_z() const { return triaxial::top_z(*sys_, st_.cell); }
  double critical_time_step() { return boundary_->critical_time_step(); }

  // ------------------------------------------------------------------ bookkeeping (run.cpp)
  void add_row(const HistoryRow& row);
  void note(const std::string& line);

  // Polled at the top of every step: signals, the test stop, checkpoints and progress.
  bool poll();
  void progress();
  void checkpoint();
  TriaxialSummary interrupted();
  TriaxialSummary summary(bool finished) const;

  TriaxialCase case_;
  TriaxialOptions options_;
  std::unique_ptr<dem::DemSystem> sys_;
  std::unique_ptr<LateralBoundary> boundary_;  // the consolidation cell until the case's boundary is installed (uses *sys_)
  TriaxialDriverState st_;
  TriaxialRecord record_;
  std::unique_ptr<HistoryCsv> csv_;
  Clock::time_point start_time_, last_checkpoint_, last_progress_, stage_clock_ = Clock::now();
  double wall_before_ = 0.0;  // s, the run's wall time before this process's segment (st_.wall_seconds when it began)
  int stage_builds_ = 0;
  int guarded_builds_ = -1;  // neighbour-list builds when the time step was last guarded
  double stage_step_seconds_ = 0.0;  // wall time of this stage's steps in this process (the stage note's step-time shares)
  ThreadCountTuner threads_{1, 1};  // set up by execute (run.threads = 0: chosen while running)
  bool voronoi_noted_ = false;  // a failed Voronoi tessellation is noted once per process
  std::int64_t progress_step_ = 0, origin_step_ = -1, polls_ = 0;
  double progress_strain_ = 0.0;
};

}  // namespace flexmem::triaxial
