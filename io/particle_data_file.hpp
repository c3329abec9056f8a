#pragma once
// Reader for the shared benchmark particle file (LAMMPS data file, atom_style sphere):
//   Atoms      : id type diameter density x y z
//   Velocities : id vx vy vz wx wy wz
// as written by bench/peers/gen_workloads.py (format: bench/PEERS.md). SI units.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace flexmem::io {

struct ParticleData {
  std::vector<Eigen::Vector3d> position;          // m, in id order (id 1 first)
  std::vector<Eigen::Vector3d> velocity;          // m/s
  std::vector<Eigen::Vector3d> angular_velocity;  // rad/s
  std::vector<double> radius;                     // m
  std::vector<double> density;                    // kg/m^3
  Eigen::Vector3d box_lo = Eigen::Vector3d::Zero(), box_hi = Eigen::Vector3d::Zero();
};

// Throws flexmem::Error naming the file and line on a missing file, a malformed line,
// an id outside 1..N, a duplicate or missing id, or a non-positive diameter/density.
ParticleData read_particle_data(const std::string& path);

}  // namespace flexmem::io
