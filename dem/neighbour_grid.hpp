#pragma once
// Cell-grid contact detection with a Verlet skin: a half neighbour list (i < j) of all
// pairs closer than r_i + r_j + skin. Rebuilt by DemSystem only when some particle has
// moved more than skin / 2 since the last build.
#include <Eigen/Core>
#include <span>
#include <vector>

namespace flexmem::dem {

// Compressed rows: partners of i are partner[row_start[i] .. row_start[i+1]), sorted, all > i.
struct NeighbourList {
  std::vector<int> row_start;
  std::vector<int> partner;
  int pairs() const { return static_cast<int>(partner.size()); }
};

// Sorted partner lists of pairs that must not appear (bonded pairs: the bond replaces the contact).
struct PairExclusions {
  std::vector<int> row_start;  // size n+1, empty = no exclusions
  std::vector<int> partner;    // sorted within each row, both directions stored
  bool excluded(int i, int j) const;
};

// Deterministic (independent of thread count). Throws flexmem::Error for a negative skin.
NeighbourList build_neighbour_list(std::span<const Eigen::Vector3d> position,
                                   std::span<const double> radius, double skin,
                                   const PairExclusions& exclusions, int threads);

}  // namespace flexmem::dem
