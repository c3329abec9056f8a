#pragma once
// The rigid cylinder of the cell as the lateral boundary (test.boundary "rigid"): it stays after
// consolidation and its servo keeps sigma_3 while shearing. Before a boundary is installed it is
// also the consolidation cell of every run. It has no state of its own beyond the DEM's.
#include "triaxial/lateral_boundary.hpp"

namespace flexmem::triaxial {

class RigidWall final : public LateralBoundary {
 public:
  explicit RigidWall(const BoundaryContext& ctx) : ctx_(ctx) {}

  // Nothing to install; with settle.rigid_stage the specimen goes through the install and release
  // stages at the shearing friction (the cylinder servo on, then the platens' too) like a membrane's.
  Installation install() override;
  void enter_stage(TriaxialStage) override;
  void before_step(TriaxialStage, std::int64_t stage_step) override;
  void before_row(TriaxialStage) override;
  void step(double dt) override { ctx_.dem.step(dt); }
  double critical_time_step() override { return ctx_.dem.critical_time_step(); }

  BoundaryVolumes volumes() const override;
  // pi R^2 of the cylinder where it is now (its servo moves it).
  double section_area() const override;
  VoronoiVolume voronoi_cells(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                              const CoreRegion& core) const override;
  double sigma3_measured(const BoundaryVolumes& volumes, double height) const override;
  double containment_radius() const override { return wall_radius(ctx_.dem, ctx_.cell); }
  // A frictionless cylinder pushes radially: 0. With walls.cylinder_friction > 0 the engine keeps only
  // the wall's total force, not where it acts: NaN.
  MembraneAxialForce axial_contact_force(double mid_z) const override;

 private:
  BoundaryContext ctx_;
};

}  // namespace flexmem::triaxial
