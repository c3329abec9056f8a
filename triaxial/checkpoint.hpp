#pragma once
// Checkpoint of a triaxial run: the complete DEM state, the driver's own state (stage,
// ids, references of the strains), the lateral boundary's own state and everything recorded
// so far, in one HDF5 file written atomically (io/atomic_file.hpp): a checkpoint is whole or
// absent, and a failed write leaves the previous one.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "triaxial/boundary_state.hpp"
#include "triaxial/cell.hpp"
#include "triaxial/output.hpp"
#include "dem/state.hpp"

namespace flexmem::triaxial {

inline constexpr const char* checkpoint_file_name = "checkpoint.h5";

// What the triaxial driver needs besides the DEM state to continue exactly where it stopped.
struct TriaxialDriverState {
  TriaxialStage stage = TriaxialStage::generate;
  std::int64_t stage_start = 0;  // step at which the stage began
  double dt = 0.0;               // s
  TriaxialCell cell;
  double growth_scale = 1.0;     // placement radius / final radius
  std::vector<double> final_radius;  // m, specimen radii after expansion
  double H0 = 0.0, V0 = 0.0, V0_radial = 0.0;  // references of Eqs. 30-31 (start of shearing)
  double V0_voronoi = 0.0;                     // m^3, the Voronoi total then
  double next_output = 0.0;      // axial strain of the next history row
  int next_snapshot = 0;
  double consolidated_porosity = 0.0, consolidated_coordination = 0.0;
  // s, wall time of this run over all its segments up to its last checkpoint (a run continued from
  // a consolidated specimen starts at 0: the consolidation is the consolidated run's)
  double wall_seconds = 0.0;
};

struct TriaxialCheckpoint {
  dem::DemState dem;
  TriaxialDriverState driver;
  TriaxialRecord record;
  BoundaryState boundary;  // the installed lateral boundary's own (none before installation)
};

// A checkpoint of another format (an older flexmem) is refused with a message saying what changed.
void write_triaxial_checkpoint(const std::filesystem::path& path, const TriaxialCheckpoint& checkpoint);
TriaxialCheckpoint read_triaxial_checkpoint(const std::filesystem::path& path);

}  // namespace flexmem::triaxial
