#pragma once
// The particle-membrane contact law on a batch of sphere-triangle contacts, as structure-of-arrays
// in one vectorized loop: the dashpot coefficients from the effective mass, then the linear law of
// dem/contact_linear.hpp, lane by lane with the same operations (the same bits as one call each).
#include "dem/contact_linear.hpp"

namespace flexmem::coupling {

struct MembraneContactBatch {
  static constexpr int capacity = 32;
  int size = 0;
  // In: masses of the particle and of the contact point (barycentric sum of the nodes' masses,
  // 0 when massless: then the particle's alone), unit normal towards the sphere, overlap,
  // velocity of the particle less the contact point's, the particle's spin r w, stored shear.
  double particle_mass[capacity], surface_mass[capacity];
  double nx[capacity], ny[capacity], nz[capacity], overlap[capacity];
  double dvx[capacity], dvy[capacity], dvz[capacity], spx[capacity], spy[capacity], spz[capacity];
  double sx[capacity], sy[capacity], sz[capacity];  // in/out: updated shear displacement
  // Out: force on the sphere, torque arm (torque -= r arm), normal force, dashpot coefficients, slid.
  double fx[capacity], fy[capacity], fz[capacity], ax[capacity], ay[capacity], az[capacity];
  double fn[capacity], cn[capacity], ct[capacity], slid[capacity];
};

// Evaluates batch.size contacts with `law` over step dt (the shear springs always advance).
void membrane_contact_batch(MembraneContactBatch& batch, const dem::LinearContactParams& law, double dt);

}  // namespace flexmem::coupling
