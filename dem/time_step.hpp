#pragma once
// Critical time step of the explicit central-difference scheme from masses and spring
// stiffnesses (contacts, wall contacts and bonds).
#include <Eigen/Core>
#include <span>

#include "dem/particles.hpp"

namespace flexmem::dem {

// One spring between particle i and particle j (j < 0: a rigid wall) along unit normal n.
struct SpringLink {
  int i = 0, j = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double normal_stiffness = 0.0;  // N/m
  double shear_stiffness = 0.0;   // N/m
};

// Per-dof diagonal estimate dt_crit = min over particles and dofs of sqrt(2 m / K_dd)
// (translation: K_dd = sum kn n_d^2 + kt (1 - n_d^2); rotation: I with sum kt r^2 (1 - n_d^2)).
// Exact for two equal masses on a spring (2 / sqrt(2 k / m)) and for a uniform chain.
// `translational` (empty, or one per particle, N/m) is added to each translational K_dd of its
// particle: terms that are not springs (force contributors, ContributorStiffness).
// Returns +infinity when no particle has a spring.
double critical_time_step(const Particles& particles, std::span<const SpringLink> links,
                          std::span<const double> translational = {});

}  // namespace flexmem::dem
