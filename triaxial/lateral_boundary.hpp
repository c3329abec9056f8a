#pragma once
// The lateral boundary of the triaxial specimen, as the stages see it. The stage machine
// (run.cpp, specimen_stages.cpp, settle_stages.cpp, shear_stage.cpp, measurements.cpp) talks
// only to this interface; triaxial/boundaries/ holds the implementations (rigid wall, bonded-ball
// membrane, FEM membrane) and the factory, the only code that reads test.boundary.
//
// Life of a boundary: the run makes the consolidation cell (the rigid cylinder) at generation;
// once the specimen is consolidated, the factory makes the case's boundary, install() puts it in
// place, and every later step goes through before_step() and step().
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/system.hpp"
#include "triaxial/boundary_state.hpp"
#include "triaxial/case.hpp"
#include "triaxial/cell.hpp"
#include "triaxial/membrane_axial_force.hpp"
#include "triaxial/output.hpp"
#include "triaxial/voronoi_volume.hpp"

namespace flexmem::triaxial {

// What a boundary works on. The engine and the case outlive the boundary.
struct BoundaryContext {
  dem::DemSystem& dem;
  const TriaxialCase& c;
  TriaxialCell cell;
  std::function<void(const std::string&)> note;  // a line for the run's notes
};

// What install() reports to the run.
struct Installation {
  bool settles = false;                           // install and release stages follow; false: shearing starts at once
  std::string time_step_reason;                   // for the time step note (settles only)
  std::string description;                        // a note line (settles only)
  std::vector<std::array<int, 3>> triangles;      // the membrane surface, into membrane_positions(), for the record
  double ball_radius = 0.0;                       // m, the membrane mesh's ball radius, for the record
};

// Volumes of the specimen inside the boundary and its mean cross-section.
struct BoundaryVolumes {
  double divergence = 0.0;     // m^3, Eq. 28
  double radial = 0.0;         // m^3, Eq. 29
  double cross_section = 0.0;  // m^2, mean cross-section V / H (the rigid cylinder: pi R^2)
};

class LateralBoundary {
 public:
  virtual ~LateralBoundary() = default;

  // ---- stages
  // Puts the boundary in place around the consolidated specimen (the cell's cylinder goes or stays).
  virtual Installation install() = 0;
  // Stage s (release, shear) starts now; the platens' motion for it is already set.
  virtual void enter_stage(TriaxialStage) {}
  // Top of every step of the install, release and shear stages, stage_step steps into the stage.
  virtual void before_step(TriaxialStage, std::int64_t /*stage_step*/) {}
  // Before a history row of those stages is measured.
  virtual void before_row(TriaxialStage) {}
  // One time step of everything that moves (the DEM, or the coupled DEM-FEM system).
  virtual void step(double dt) = 0;
  // Stable step estimate of what step() advances, s.
  virtual double critical_time_step() = 0;

  // ---- measurements
  virtual BoundaryVolumes volumes() const = 0;
  // The cross-section sigma_1 is measured on before shearing, m^2 (the platens' servo uses the same).
  virtual double section_area() const = 0;
  // sigma_3 the boundary exerts on the specimen, Pa, with the row's volumes and platen distance.
  virtual double sigma3_measured(const BoundaryVolumes& volumes, double height) const = 0;
  // Radical Voronoi cells of the specimen spheres between the platens, closed by this boundary.
  virtual VoronoiVolume voronoi_cells(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                                      const CoreRegion& core) const = 0;
  // Whether the install stage may end on this row (beside the unbalanced force): a membrane that
  // takes over from the rigid cylinder waits until the cylinder carries nothing.
  virtual bool installed(const HistoryRow&) const { return true; }
  // Mean net force on the free membrane nodes over their mean Eq. 27 force; 0 without a membrane.
  virtual double unbalanced_ratio() const { return 0.0; }
  // Kinetic energy of the boundary's own nodes beyond the DEM particles, J.
  virtual double kinetic_energy() const { return 0.0; }
  // Membrane node positions (snapshots, profile, barrelling); empty without a membrane.
  virtual std::vector<Eigen::Vector3d> membrane_positions() const { return {}; }
  // Force the specimen exerts on each membrane node through contact, N (snapshot fields); empty without a membrane.
  virtual std::vector<Eigen::Vector3d> membrane_contact_forces() const { return {}; }
  // Axial force the boundary's contacts exert on the specimen above / below mid_z, N (membrane_axial_force.hpp).
  virtual MembraneAxialForce axial_contact_force(double mid_z) const {
    return membrane_axial_force(membrane_positions(), membrane_contact_forces(), mid_z);
  }
  // A specimen particle centre farther from the axis than this + radius_max has escaped, m.
  virtual double containment_radius() const = 0;
  // Checks of the boundary itself at output rows; throws flexmem::Error, may note.
  virtual void check(std::int64_t /*step*/) {}

  // ---- checkpoints (the DEM state is saved by the run)
  virtual BoundaryState save() const { return {}; }
  virtual void restore(const BoundaryState&) {}
};

// The boundary named by test.boundary, not yet installed. A new boundary is one file in
// triaxial/boundaries/ and one line in factory.cpp. Throws flexmem::Error naming the key, the
// value and the allowed values for an unknown name.
std::unique_ptr<LateralBoundary> make_lateral_boundary(const BoundaryContext& ctx);

// The rigid cylinder of generation and consolidation, before the case's boundary is installed.
std::unique_ptr<LateralBoundary> make_consolidation_cell(const BoundaryContext& ctx);

// The allowed values of test.boundary, in the order flexmem compare runs them.
const std::vector<std::string>& lateral_boundary_names();

// The stages after the boundary's installation (its state is in the checkpoint from then on).
inline bool boundary_installed(TriaxialStage s) {
  return s == TriaxialStage::install || s == TriaxialStage::release || s == TriaxialStage::shear || s == TriaxialStage::done;
}

}  // namespace flexmem::triaxial
