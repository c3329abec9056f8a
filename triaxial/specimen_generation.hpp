#pragma once
// Random loose packing of spheres in a cylinder: radii uniform in [r_min, r_max] from a seed,
// placed by random sequential addition (no overlaps with each other or the walls). The
// radius-expansion step that densifies the packing runs in the DEM time loop (triaxial/specimen_stages.cpp).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace flexmem::triaxial {

// Portable generator (std distributions differ between standard libraries): splitmix64.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1)
 private:
  std::uint64_t state_;
};

// n radii uniform in [radius_min, radius_max] (m).
std::vector<double> sample_radii(int n, double radius_min, double radius_max, SeededRandom& rng);

// Centres of spheres with the given radii inside the cylinder of radius `cylinder_radius`
// around the z axis between z = bottom_z and z = top_z, touching neither each other nor the
// walls. Larger spheres are placed first. Throws flexmem::Error if a sphere finds no room
// after `attempts` tries (the packing is too dense for random sequential addition).
std::vector<Eigen::Vector3d> place_in_cylinder(const std::vector<double>& radii, double cylinder_radius, double bottom_z,
                                               double top_z, SeededRandom& rng, int attempts = 20000);

}  // namespace flexmem::triaxial
