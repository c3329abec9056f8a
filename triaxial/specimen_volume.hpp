#pragma once
// Volume of a specimen enclosed by a triangulated membrane and two horizontal platens
// (axis z), by the divergence theorem (Eq. 28, with the 1/3, docs/paper_errata.md) and by the
// radial polyhedron (Eq. 29, one cone per platen face, docs/paper_errata.md). Eq. 29 sums signed
// tetrahedron volumes (the paper's |.| over-counts where the membrane folds into surface voids
// and the surface is not star-shaped from the interior point), so it is exact for any closed surface.
//
// The membrane may extend beyond the platens: triangles are clipped to the slab
// bottom_z <= z <= top_z and the two platen faces are closed by fans over the cut
// (and over any mesh boundary edges inside the slab). Ball-membrane nodes are ball
// centres; `offset` moves the surface to the specimen side of the balls first.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace flexmem::triaxial {

struct SpecimenVolume {
  double divergence = 0.0;         // m^3, Eq. 28: (1/3) sum x_c . n A over membrane and platen faces
  double radial_polyhedron = 0.0;  // m^3, Eq. 29: signed tetrahedra to the membrane + cones to both platens
  double bottom_area = 0.0;        // m^2, S_end of the bottom platen (cross-section of the surface there)
  double top_area = 0.0;           // m^2, S_end of the top platen
  double height = 0.0;             // m, top_z - bottom_z
  Eigen::Vector3d interior_point = Eigen::Vector3d::Zero();  // m, apex used by Eq. 29
};

// Node positions moved by `offset` (m, >= 0) against the area-weighted node normal, i.e. towards
// the inside for an outward-oriented membrane; nodes on no triangle stay where they are.
std::vector<Eigen::Vector3d> offset_surface(const std::vector<std::array<int, 3>>& triangles,
                                            const std::vector<Eigen::Vector3d>& positions, double offset);

// Both volumes of the region bounded by the (offset) membrane and the platen planes
// z = bottom_z and z = top_z. interior_point defaults to the centroid of the nodes inside the
// slab at mid-height. Throws flexmem::Error if top_z <= bottom_z, offset < 0 or no triangle
// lies between the platens.
SpecimenVolume specimen_volume(const std::vector<std::array<int, 3>>& triangles,
                               const std::vector<Eigen::Vector3d>& positions, double bottom_z, double top_z,
                               double offset = 0.0, std::optional<Eigen::Vector3d> interior_point = std::nullopt);

}  // namespace flexmem::triaxial
