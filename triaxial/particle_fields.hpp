#pragma once
// Per-particle fields for the snapshots: displacement since the start of shear, the number of
// specimen-specimen contacts and the Love-Weber mean stress of each sphere from those contacts,
//   sigma_mean = -(1 / 3V) sum_c f_c . r_c,  V = 4/3 pi r^3,
// with f_c the contact force on the sphere and r_c its centre-to-contact-point vector (compression
// positive). Contacts with the platens and the membrane are left out, as in the coordination number.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dem/system.hpp"

namespace flexmem::triaxial {

struct ParticleFields {
  std::vector<Eigen::Vector3d> displacement_shear;  // m (empty before shear)
  std::vector<std::int64_t> contact_count;
  std::vector<double> mean_stress;                  // Pa, compression > 0
};

// For particles 0 .. n-1 (`position`, `radius` hold at least n); contacts with an index >= n are
// skipped. `shear_start`: positions at the start of shear, n of them, or empty.
ParticleFields particle_fields(const std::vector<dem::ContactView>& contacts, const std::vector<Eigen::Vector3d>& position,
                               const std::vector<double>& radius, int n, const std::vector<Eigen::Vector3d>& shear_start);

}  // namespace flexmem::triaxial
