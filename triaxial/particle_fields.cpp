#include "triaxial/particle_fields.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace flexmem::triaxial {

ParticleFields particle_fields(const std::vector<dem::ContactView>& contacts, const std::vector<Eigen::Vector3d>& position,
                               const std::vector<double>& radius, int n, const std::vector<Eigen::Vector3d>& shear_start) {
  if (!shear_start.empty() && shear_start.size() != static_cast<std::size_t>(n))
    throw Error("particle fields: " + std::to_string(shear_start.size()) + " shear-start positions for " + std::to_string(n) + " particles");
  ParticleFields f;
  f.contact_count.assign(n, 0);
  std::vector<double> virial(n, 0.0);  // sum f_c . r_c, N m
  for (const dem::ContactView& c : contacts) {
    if (c.i >= n || c.j >= n) continue;
    const Eigen::Vector3d on_i = c.normal_force * c.normal + c.shear_force;  // normal points from j to i
    // Contact point in the middle of the overlap, on the line of centres.
    const Eigen::Vector3d r_i = -(radius[c.i] - 0.5 * c.overlap) * c.normal, r_j = (radius[c.j] - 0.5 * c.overlap) * c.normal;
    virial[c.i] += on_i.dot(r_i);
    virial[c.j] += (-on_i).dot(r_j);
    ++f.contact_count[c.i];
    ++f.contact_count[c.j];
  }
  f.mean_stress.resize(n);
  for (int i = 0; i < n; ++i) f.mean_stress[i] = -virial[i] / (4.0 * M_PI * std::pow(radius[i], 3));  // 3V = 4 pi r^3
  if (!shear_start.empty()) {
    f.displacement_shear.resize(n);
    for (int i = 0; i < n; ++i) f.displacement_shear[i] = position[i] - shear_start[i];
  }
  return f;
}

}  // namespace flexmem::triaxial
