#pragma once
// Energy book-keeping (J), for tests and monitoring. Stored energies are evaluated from
// the current state; work and dissipation are accumulated step by step when
// DemConfig::track_energy is on. Work of constraint forces on fixed dofs is not counted.
namespace flexmem::dem {

struct EnergyBook {
  double kinetic_translation = 0.0;
  double kinetic_rotation = 0.0;
  double contact_spring = 0.0;     // 1/2 kn delta^2 + 1/2 kt |shear|^2, particle and wall contacts
  double bond_spring = 0.0;        // 1/2 Kn (L - L0)^2 + 1/2 Ks |shear|^2
  double dissipated_viscous = 0.0; // contact and bond dashpots (accumulated)
  double dissipated_friction = 0.0;// Coulomb sliding (accumulated)
  double dissipated_local = 0.0;   // Cundall local damping (accumulated)
  double work_gravity = 0.0;       // done on the particles (accumulated)
  double work_external = 0.0;      // external_force (accumulated; force contributors' work is not counted)
  double work_walls = 0.0;         // done by moving walls on the particles (accumulated)

  double kinetic() const { return kinetic_translation + kinetic_rotation; }
  // kinetic + springs - (works) + (dissipated): constant in an exact integration.
  double balance() const {
    return kinetic() + contact_spring + bond_spring + dissipated_viscous + dissipated_friction +
           dissipated_local - work_gravity - work_external - work_walls;
  }
};

}  // namespace flexmem::dem
