#pragma once
// The complete state of a DemSystem as plain data: DemSystem::get_state() takes it out,
// DemSystem(state) / put_state() puts it back, io/dem_state_file writes it to HDF5.
// A run restarted from it is bitwise identical to one that did not stop.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dem/contact_bond.hpp"
#include "dem/contact_linear.hpp"
#include "dem/energy.hpp"
#include "dem/material.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace flexmem::dem {

struct DemConfig {
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();     // m/s^2
  double skin = -1.0;            // m, Verlet skin; < 0: 0.1 * the mean radius at the first build
  int threads = 0;               // OpenMP threads; 0 = omp_get_max_threads()
  bool track_energy = false;     // accumulate work and dissipation (costs ~10 %)
  // Dashpots corrected towards the end-of-step velocity, so that they no longer limit the
  // stable step (docs/time_step.md); false: read at the half-step velocity, as LAMMPS does.
  bool implicit_dashpots = false;
  Eigen::Vector3d radial_axis_point = Eigen::Vector3d::Zero();  // for Dof::fix_radial
  Eigen::Vector3d radial_axis = Eigen::Vector3d::UnitZ();
};

// A particle-particle contact with its history (touching, or with non-zero shear).
struct ContactHistory {
  int i = 0, j = 0;              // i < j
  Eigen::Vector3d shear = Eigen::Vector3d::Zero();
};

// A particle-wall contact with its history. wall: plane walls 0..P-1, then cylinders P..
struct WallContactHistory {
  int wall = 0, particle = 0;
  Eigen::Vector3d shear = Eigen::Vector3d::Zero();
};

struct DemState {
  DemConfig config;
  double time = 0.0;             // s
  std::int64_t step = 0;
  Particles particles;
  std::vector<Material> materials;
  int contact_table_size = 0;    // number of materials the table was built for
  std::vector<LinearContactParams> contact_table;  // [a * size + b], symmetric
  std::vector<unsigned char> contact_table_set;    // 1 where set_contact was called
  std::vector<BondParams> bond_params;
  std::vector<Bond> bonds;
  std::vector<PlaneWall> plane_walls;
  std::vector<CylinderWall> cylinder_walls;
  std::vector<WallLoad> plane_wall_loads;
  std::vector<WallLoad> cylinder_wall_loads;
  std::vector<ContactHistory> contacts;
  std::vector<WallContactHistory> wall_contacts;
  // Positions at the last neighbour-list build (empty: no list yet): the list is rebuilt
  // from them on restore so pair order, hence every rounding, is as in the uninterrupted run.
  std::vector<Eigen::Vector3d> neighbour_reference;
  double skin = 0.0;             // m, resolved skin of that build
  bool forces_current = false;   // Particles::force holds the forces at `time`
  EnergyBook energy;             // accumulated parts
};

}  // namespace flexmem::dem
