#pragma once
// A small triaxial-like specimen for the engine tests: spheres (ids first) inside a bonded-ball
// hex membrane (ids after), the membrane bulged outward at mid-height after bonding (bonds
// stretched), the outer spheres pressed into it, platens as plane walls, gravity on.
// ~1000 spheres + ~2800 balls: above the engine's serial threshold, so 2 threads split the work.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dem/system.hpp"
#include "meshes/hex_cylinder.hpp"

namespace flexmem::dem::testing {

struct MembraneSpecimen {
  DemSystem sys;
  int particles = 0;        // ids [0, particles)
  int balls = 0;            // ids [particles, particles + balls)
  int mat_particle = 0, mat_membrane = 0;
  meshes::HexCylinder hex;  // the membrane as generated (before the bulge)
};

// bulge: radial outward displacement at mid-height (m), sine profile, zero at the platens.
// membrane_self_contact: non-bonded membrane balls touch (folds), as in the triaxial for Poisson <= 1/3.
// balls = false: the spheres and platens alone (for an FEM membrane on s.hex.mesh).
inline MembraneSpecimen make_membrane_specimen(int threads, double bulge = 0.0, bool membrane_self_contact = true,
                                               unsigned seed = 3, bool balls = true) {
  MembraneSpecimen s{DemSystem([&] {
    DemConfig c;
    c.threads = threads;
    c.gravity = {0, 0, -9.81};
    c.track_energy = true;
    return c;
  }()), 0, 0, 0, 0, meshes::HexCylinder{}};
  DemSystem& d = s.sys;
  const double R = 0.012, H = 0.02, r_ball = 0.0004, r_lo = 0.8e-3, r_hi = 1.0e-3;
  s.mat_particle = d.add_material({2500.0, 1.0, 0.05});
  s.mat_membrane = d.add_material({1000.0, 1.0, 0.05});
  LinearContactParams grain;
  grain.normal_stiffness = 1e4;
  grain.shear_stiffness = 5e3;
  grain.friction = 0.5;
  grain.normal_damping_ratio = 0.3;
  d.set_contact(s.mat_particle, s.mat_particle, grain);
  LinearContactParams skin_law = grain;
  skin_law.normal_stiffness = 2e3;
  skin_law.shear_stiffness = 1e3;
  d.set_contact(s.mat_particle, s.mat_membrane, skin_law);
  if (membrane_self_contact) {
    LinearContactParams self;
    self.normal_stiffness = 300.0;
    self.shear_stiffness = 100.0;
    d.set_contact(s.mat_membrane, s.mat_membrane, self);
  } else {
    d.set_no_contact(s.mat_membrane, s.mat_membrane);
  }
  meshes::CylinderSpec spec;
  spec.radius = R;
  spec.height = H;
  spec.ball_radius = r_ball;
  s.hex = meshes::make_hex_cylinder(spec);
  auto bulged_radius = [&](double z) { return R + bulge * std::sin(std::numbers::pi * std::clamp(z / H, 0.0, 1.0)); };
  // Spheres on a cubic lattice inside, and a ring per layer just inside the membrane that
  // overlaps its balls by 0.05-0.25 r.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double a = 2.05 * r_hi;
  auto add = [&](double x, double y, double z) {
    const double r = r_lo + (r_hi - r_lo) * u(rng);
    d.add_particle({x, y, z}, r, s.mat_particle, {0.02 * (u(rng) - 0.5), 0.02 * (u(rng) - 0.5), 0.0},
                   {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
  };
  for (double z = r_hi; z < H - r_hi; z += a) {
    const double ring = bulged_radius(z) - r_ball - 0.75 * r_hi;
    for (double y = -R; y <= R; y += a)
      for (double x = -R; x <= R; x += a)
        if (std::hypot(x, y) < ring - a) add(x, y, z);
    const int around = static_cast<int>(2.0 * std::numbers::pi * ring / a);
    for (int k = 0; k < around; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / around;
      add(ring * std::cos(phi), ring * std::sin(phi), z);
    }
  }
  s.particles = d.particles().size();
  auto add_platens = [&](int material) {
    PlaneWall bottom, top;
    bottom.material = top.material = material;
    bottom.normal = Vec3::UnitZ();
    top.normal = -Vec3::UnitZ();
    top.point = {0, 0, H};
    d.add_plane_wall(bottom);
    d.add_plane_wall(top);
  };
  if (!balls) {
    add_platens(s.mat_particle);
    return s;
  }
  for (const auto& x : s.hex.mesh.nodes) d.add_particle(x, s.hex.ball_radius, s.mat_membrane);
  s.balls = d.particles().size() - s.particles;
  BondParams bond;
  bond.normal_stiffness = 270.0;
  bond.shear_stiffness = 100.0;
  bond.normal_damping_ratio = bond.shear_damping_ratio = 0.1;
  std::vector<std::array<int, 2>> edges;
  for (const meshes::Edge& e : meshes::unique_edges(s.hex.mesh))
    edges.push_back({s.particles + e.nodes[0], s.particles + e.nodes[1]});
  d.add_bonds(edges, d.add_bond_params(bond));
  for (int k = 0; k < s.balls; ++k) {  // bulge after bonding: the bonds are stretched
    Vec3& x = d.particles().position[s.particles + k];
    const double rho = std::hypot(x.x(), x.y());
    const double grow = bulged_radius(x.z()) / rho;
    x.x() *= grow;
    x.y() *= grow;
  }
  for (const char* ring : {"bottom_ring", "top_ring"})
    for (int k : s.hex.mesh.node_sets.at(ring)) d.particles().fixity[s.particles + k] = fix_translation;
  d.invalidate_neighbours();
  const int platen = d.add_material({2500.0, 1.0, 0.0});
  d.set_contact(platen, s.mat_particle, grain);
  d.set_no_contact(platen, s.mat_membrane);  // as in the triaxial cell
  d.set_no_contact(platen, platen);
  add_platens(platen);
  return s;
}

}  // namespace flexmem::dem::testing
