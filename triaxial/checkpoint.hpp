#pragma once
// Checkpoint of a triaxial run: the complete DEM state, the driver's own state (stage,
// ids, references of the strains) and everything recorded so far, in one HDF5 file
// written atomically (io/atomic_file.hpp): a checkpoint is whole or absent, a failed one leaves the last.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "triaxial/fem_membrane.hpp"
#include "triaxial/output.hpp"
#include "dem/checkpoint.hpp"

namespace flexmem::triaxial {

inline constexpr const char* checkpoint_file_name = "checkpoint.h5";

// What the triaxial driver needs besides the DEM state to continue exactly where it stopped.
struct TriaxialDriverState {
  TriaxialStage stage = TriaxialStage::generate;
  std::int64_t stage_start = 0;  // step at which the stage began
  double dt = 0.0;               // s
  int specimen = 0;              // specimen particles are ids [0, specimen)
  int membrane_first = -1, membrane_count = 0;  // membrane node k is particle membrane_first + k
  int mat_specimen = 0, mat_platen = 1, mat_cylinder = 2, mat_membrane = -1;
  int bottom = 0, top = 1, cylinder = 0;        // wall ids
  double growth_scale = 1.0;     // placement radius / final radius
  std::vector<double> final_radius;  // m, specimen radii after expansion
  std::vector<int> band;         // membrane nodes clamped beyond the platens
  double membrane_density_scale = 1.0, membrane_radius = 0.0, membrane_ball_radius = 0.0;
  double H0 = 0.0, V0 = 0.0, V0_radial = 0.0;  // references of Eqs. 30-31 (start of shearing)
  double next_output = 0.0;      // axial strain of the next history row
  int next_snapshot = 0;
  double consolidated_porosity = 0.0, consolidated_coordination = 0.0;
  double specimen_critical_dt = 0.0;  // s, the specimen's own estimate before the membrane (auto density)
};

struct TriaxialCheckpoint {
  dem::DemState dem;
  TriaxialDriverState driver;
  TriaxialRecord record;
  std::optional<FemMembraneCheckpoint> fem;  // boundary = "fem" once installed
};

void write_triaxial_checkpoint(const std::filesystem::path& path, const TriaxialCheckpoint& checkpoint);
TriaxialCheckpoint read_triaxial_checkpoint(const std::filesystem::path& path);

}  // namespace flexmem::triaxial
