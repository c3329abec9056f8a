#pragma once
// Particle material: density, density scaling and local (Cundall) damping.
#include <string>

namespace flexmem::dem {

struct Material {
  double density = 2500.0;     // kg/m^3, true density (gravity acts on the true mass)
  double density_scale = 1.0;  // -, multiplies inertial mass and inertia (quasi-static runs); > 0
  double local_damping = 0.0;  // -, Cundall alpha in [0, 1): F -= alpha |F| sign(v) per dof
};

// Throws flexmem::Error naming the field, value and allowed range; `what` names the material.
void validate(const Material& m, const std::string& what);

}  // namespace flexmem::dem
