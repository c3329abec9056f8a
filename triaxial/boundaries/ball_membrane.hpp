#pragma once
// The bonded-ball membrane (test.boundary "ball", paper §3): balls on the nodes of the hex
// cylinder mesh at R_wall + gap r, joined by Eq. 25 bonds along the mesh edges, DEM particles
// after the specimen's (ids first_ .. first_ + count_ - 1), stepped with it by the engine.
// With the area term (membrane.area_term, docs/area_term.md) the bonds take their triangles'
// shares and each triangle adds an area term, a force contributor of the engine.
#include <vector>

#include "dem/area_term.hpp"
#include "dem/force_contributors.hpp"
#include "triaxial/boundaries/membrane_boundary.hpp"

namespace flexmem::triaxial {

class BallMembrane final : public MembraneBoundary {
 public:
  explicit BallMembrane(const BoundaryContext& ctx) : MembraneBoundary(ctx) {}

  Installation install() override;
  void step(double dt) override { ctx_.dem.step(dt); }
  double critical_time_step() override { return ctx_.dem.critical_time_step(); }
  std::vector<Eigen::Vector3d> membrane_positions() const override;
  std::vector<Eigen::Vector3d> membrane_contact_forces() const override;
  // The ball centres start at R; a particle between balls reaches at most one ball diameter beyond.
  double containment_radius() const override { return membrane_radius_ + 2.0 * ball_radius_; }
  void check(std::int64_t step) override;  // a ball torn out of the lattice stops the run, named

 private:
  int node_count() const override { return count_; }
  Eigen::Vector3d node(int k) const override { return ctx_.dem.particles().position[first_ + k]; }
  Eigen::Vector3d node_force(int k) const override { return ctx_.dem.particles().force[first_ + k]; }
  void free_all_nodes() override;
  void clamp(int k, const Eigen::Vector3d& velocity) override;
  void apply_pressure(std::vector<Eigen::Vector3d> forces) override;
  double outward_contact_force() const override;
  double surface_offset() const override { return ball_radius_; }
  void save_own(BoundaryState& state) const override;
  void restore_own(const BoundaryState& state) override;

  // The mass bound of install() can be too optimistic (a ball may touch more particles): raise the
  // membrane's mass while that raises the engine's estimate; stop when something else (specimen
  // contacts) limits it. Returns the factor applied.
  double raise_membrane_mass(double dt_specimen);
  void register_area_terms();  // (re)registers the contributor; none without area terms
  void scale_membrane_mass(double factor);

  int first_ = -1, count_ = 0;  // membrane node k is particle first_ + k
  double membrane_radius_ = 0.0, ball_radius_ = 0.0;  // m, R and r of the installed mesh
  std::vector<dem::AreaTerm> area_terms_;             // membrane-local node ids; empty: pair bonds only
  std::vector<double> area_node_stiffness_;           // N/m per node, the area terms' share of the time-step estimate
  dem::ForceRegistration area_registration_;
};

}  // namespace flexmem::triaxial
