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

// Bodies in groups (DemSystem: one per material) with a symmetric interaction table: pairs
// of groups that never interact are not searched, and each group gets a grid sized by its
// own largest radius, so small bodies (membrane balls) are not searched on the grid of the
// large ones (grains) among themselves; two groups meet by the smaller one's bodies asking
// the larger one's grid. Same list as above, less the non-interacting pairs.
struct SearchGroups {
  std::span<const int> group;               // per body, in [0, count)
  int count = 0;
  std::span<const unsigned char> interacts;  // count x count, 1 = the pair may touch
};
NeighbourList build_neighbour_list(std::span<const Eigen::Vector3d> position,
                                   std::span<const double> radius, double skin,
                                   const PairExclusions& exclusions, int threads, const SearchGroups& groups);

}  // namespace flexmem::dem
