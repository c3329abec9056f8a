#pragma once
// Radial profile of a deformed membrane (barrelling): mean distance of the membrane nodes
// from the specimen axis in equal height bins between the platens.
#include <Eigen/Core>
#include <vector>

namespace flexmem::triaxial {

struct MembraneProfile {
  std::vector<double> z;       // m, bin centres
  std::vector<double> radius;  // m, mean radial distance of the nodes in the bin (NaN if empty)
  std::vector<int> nodes;      // nodes per bin
};

// Axis: vertical through (axis_x, axis_y). Throws flexmem::Error for bins < 1 or top_z <= bottom_z.
MembraneProfile membrane_profile(const std::vector<Eigen::Vector3d>& positions, double bottom_z, double top_z, int bins,
                                 double axis_x = 0.0, double axis_y = 0.0);

// Barrelling: largest bin radius over the mean of the two end bins, minus 1 (0 for a cylinder).
double barrelling(const MembraneProfile& profile);

}  // namespace flexmem::triaxial
