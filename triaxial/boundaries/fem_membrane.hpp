#pragma once
// The FEM membrane (test.boundary "fem"): the explicit SVK membrane (fem/explicit_membrane) on the
// hex cylinder mesh of the ball membrane, its contact surface (t / 2 inside the mid-surface) at the
// wall radius, coupled to the specimen by sphere-triangle contacts in one time loop
// (coupling/coupled_membrane_system), with the Eq. 27 follower pressure on its nodes.
#include <cstdint>
#include <memory>
#include <vector>

#include "triaxial/boundaries/membrane_boundary.hpp"

namespace flexmem::triaxial {

class FemMembrane final : public MembraneBoundary {
 public:
  explicit FemMembrane(const BoundaryContext& ctx);
  ~FemMembrane() override;

  Installation install() override;
  void step(double dt) override;
  // min(DEM, membrane elements, sphere-membrane contact), s.
  double critical_time_step() override;
  double kinetic_energy() const override;
  std::vector<Eigen::Vector3d> membrane_positions() const override;
  // The sphere-triangle contact reactions of the last force evaluation.
  std::vector<Eigen::Vector3d> membrane_contact_forces() const override;
  // A sphere inside the FEM surface has its centre within the widest node ring (the bulge).
  double containment_radius() const override;
  // Inverted elements stop the run; folded ones are noted as they double.
  void check(std::int64_t step) override;

 private:
  struct Model;  // the membrane, its contacts and the coupled loop (fem_membrane.cpp)

  int node_count() const override;
  Eigen::Vector3d node(int k) const override;
  // After the nodes' local damping (the SVK loop applies it to the stored force).
  Eigen::Vector3d node_force(int k) const override;
  void free_all_nodes() override;
  void clamp(int k, const Eigen::Vector3d& velocity) override;
  void apply_pressure(std::vector<Eigen::Vector3d> forces) override;
  double outward_contact_force() const override;
  double surface_offset() const override { return 0.5 * ctx_.c.membrane.thickness; }
  void save_own(BoundaryState& state) const override;
  void restore_own(const BoundaryState& state) override;

  std::unique_ptr<Model> model_;  // after install() or restore()
  double mass_scale_ = 1.0;       // of the membrane's density (automatic or 1), rebuilds the model on restore
  int reported_folds_ = 0;        // folded elements last noted
};

}  // namespace flexmem::triaxial
