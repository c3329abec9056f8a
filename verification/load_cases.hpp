#pragma once
// Static verification experiments on a cylindrical membrane, identical loads for all models:
//   tension          axial force F on the top ring, bottom ring held axially, rings radially free
//   pressure         internal pressure p (Eq. 27 nodal loads), free ends
//   clamped-pressure internal pressure, both end rings clamped (shell: rotations too)
// Models: ball (bonded-ball network with rotations, dem/bond_network_stiffness), fem (CST
// membrane), shell (CST + DKT flat shell). All are solved with CHOLMOD.
//
// Zero-energy modes, restrained deliberately (dofs in the cylindrical node frame e_r, e_theta, e_z):
//  * A membrane cylinder with free end rings has ~2N inextensional mechanisms (u_r ~ cos n theta
//    with u_theta = -sin n theta / n) plus the rigid-body modes; for an even ring count N the
//    lattice also folds in a zig-zag (Kresling-like) mode with u_r alternating around each ring.
//  * Restraint::symmetry (default on the hex lattice): the loads are axisymmetric and every hex
//    node lies on a mirror plane through the axis, so the exact solution has u_theta = 0 and, for
//    the rotation pseudovector, w_r = w_z = 0 at every node. These are imposed (exact elimination);
//    they remove every mechanism except the zig-zag (below) and leave 2 (fem), 3 (ball: u_r, u_z,
//    w_theta) or 3 (shell) free dofs per node. They carry no load, and each run checks it:
//    `symmetry_reaction` = largest restraint reaction / largest nodal load (~1e-13).
//  * Restraint::minimal (--restraint minimal; the default for a mesh read from a file): only
//    u_theta = 0 on the two end rings (that kills all continuum inextensional modes and the
//    rotation about z); ball rotations free. On a file mesh the reaction check then measures
//    how far the mesh is from axisymmetric.
//  * Zig-zag and its kin: on the hex lattice the membrane models (fem, ball) get springs
//    k (u_i - u_j)^2 on the radial and circumferential dofs of the ring edges (k = E t). They are
//    exactly neutral: by the C_N symmetry all nodes of a ring move alike, so the exact solution
//    stretches none of them and the unique solution of the stabilised system is that solution.
//    Checked each run: `ring_stabilisation_force` (relative, ~1e-13).
//  * Axial translation: tension holds the bottom ring axially (the physical support); free
//    pressure fixes u_z at one bottom-ring node only (net axial load is zero, so no reaction).
//  * Ball rotations when nu = 1/3 (Ks = 0) carry no energy at all and are eliminated.
//  * Ring averages (the reported numbers) are blind to every non-axisymmetric mode anyway; the
//    tests check that symmetry and minimal restraints give the same answer.
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "dem/area_term.hpp"
#include "meshes/cylinder_geometry.hpp"
#include "meshes/cylinder_spec.hpp"
#include "meshes/surface_mesh.hpp"

namespace flexmem::verification {

enum class VerificationLoad { tension, pressure, clamped_pressure };
enum class MembraneModel { ball, fem, shell };
// lattice: equilateral lattice, bond length fitted to the circumference (2 r_actual);
// nominal: rows spaced for the requested bond length 2 r, ring chords fitted to the
// circumference, so the triangles are isosceles (a lattice that "does not fit").
enum class BondLength { lattice, nominal };

VerificationLoad parse_verification_load(const std::string& text);
MembraneModel parse_membrane_model(const std::string& text);
BondLength parse_bond_length(const std::string& text);
// automatic: symmetry on the hex lattice, minimal on a mesh read from a file.
enum class Restraint { automatic, symmetry, minimal };
Restraint parse_restraint(const std::string& text);
std::string to_string(Restraint restraint);
std::string to_string(VerificationLoad load);
std::string to_string(MembraneModel model);
std::string to_string(BondLength bond_length);

struct VerificationCase {
  VerificationLoad load = VerificationLoad::tension;
  MembraneModel model = MembraneModel::ball;
  meshes::CylinderSpec cylinder;  // R = 25 mm, H = 98 mm (paper §4.6), ratio R/r
  double youngs = 1.25e6;         // Pa
  double poisson = 0.2;
  double thickness = 3e-4;        // m
  double force = 0.1;             // N (tension)
  double pressure = 100.0;        // Pa (internal, pressure cases)
  std::string mesh_file;          // .msh instead of the hex lattice (empty: hex)
  BondLength bond_length = BondLength::lattice;
  double end_bond_factor = 1.0;   // ball model: stiffness factor of the end-ring bonds (1 = every edge alike)
  Restraint restraint = Restraint::automatic;
  // ball model: pair bonds + area term per triangle (dem/area_term.hpp); auto = on for nu > 1/3,
  // a mesh file or the nominal bond length. fem and shell take only auto or off.
  dem::AreaTermMode area_term = dem::AreaTermMode::automatic;
};

// Whether the ball model of `c` gets the area term (false for fem and shell); throws
// flexmem::Error for an area term the model cannot take.
bool uses_area_term(const VerificationCase& c);

// Throws flexmem::Error naming the parameter for invalid input (before any work is done).
void validate(const VerificationCase& c);

struct VerificationResult {
  meshes::SurfaceMesh mesh;
  meshes::CylinderGeometry geometry;
  int nodes = 0, dofs = 0;
  double actual_ratio = 0.0;   // node radius / (mean bond length / 2)
  double numeric = 0.0;        // elongation (tension) or mid-height radial displacement, m
  double analytic = 0.0;       // for the mesh's actual dimensions
  double rel_error = 0.0;
  double analytic_nominal = 0.0;  // for the requested R and H
  double rel_error_nominal = 0.0;
  double seconds = 0.0;        // mesh + assembly + solve
  double solve_seconds = 0.0;  // factorisation + solve
  double symmetry_reaction = 0.0;
  double residual = 0.0;
  Restraint restraint = Restraint::automatic;  // as resolved for this run
  bool area_term = false;                      // as resolved for this run (ball model)
  std::vector<Eigen::Vector3d> displacements;  // global components per node
  meshes::RingProfile profile;
  std::vector<std::pair<std::string, double>> extras;  // further numbers for summary.json
};

VerificationResult run_verification(const VerificationCase& c);

}  // namespace flexmem::verification
