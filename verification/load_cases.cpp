#include "verification/load_cases.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "verification/cylinder_analytic.hpp"
#include "dem/bond_network_stiffness.hpp"
#include "dem/membrane_pressure.hpp"
#include "dem/membrane_stiffness.hpp"
#include "fem/assembly.hpp"
#include "linalg/sparse_solver.hpp"
#include "core/error.hpp"
#include "meshes/hex_cylinder.hpp"
#include "meshes/msh_io.hpp"

namespace flexmem::verification {
namespace {

enum Component { radial = 0, circumferential = 1, axial = 2 };

struct BuiltMesh {
  meshes::SurfaceMesh mesh;
  double ratio = 0.0;
};

BuiltMesh build_mesh(const VerificationCase& c) {
  if (!c.mesh_file.empty()) {
    BuiltMesh b;
    b.mesh = meshes::read_msh(c.mesh_file);
    return b;
  }
  meshes::CylinderSpec spec = c.cylinder;
  spec.kind = meshes::MeshKind::hex;
  spec.extension = 0.0;
  if (c.bond_length == BondLength::lattice) {
    meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
    return {std::move(hex.mesh), hex.ratio};
  }
  // nominal: same rings, rows re-spaced so that the diagonal bonds have the requested length 2 r.
  const meshes::HexCylinder probe = meshes::make_hex_cylinder(spec);
  const double r = meshes::requested_ball_radius(spec);
  const double half_chord = 2.0 * spec.radius * std::sin(M_PI / (2.0 * probe.balls_per_ring));
  if (2.0 * r <= half_chord) throw Error("bond-length nominal: the requested ball radius is too small for the ring");
  const double spacing = std::sqrt(4.0 * r * r - half_chord * half_chord);
  meshes::CylinderSpec stretched = spec;
  stretched.height = spec.height * probe.row_spacing / spacing;  // gives round(H / spacing) + 1 rows
  meshes::HexCylinder hex = meshes::make_hex_cylinder(stretched);
  for (auto& x : hex.mesh.nodes) x.z() *= spacing / hex.row_spacing;
  return {std::move(hex.mesh), hex.ratio};
}

std::vector<Eigen::Vector3d> nodal_loads(const VerificationCase& c, const meshes::SurfaceMesh& mesh,
                                         const meshes::CylinderGeometry& g) {
  std::vector<Eigen::Vector3d> f(mesh.nodes.size(), Eigen::Vector3d::Zero());
  if (c.load == VerificationLoad::tension) {
    for (int v : g.top_ring) f[v].z() += c.force / static_cast<double>(g.top_ring.size());
    return f;
  }
  // Internal pressure acts along the outward normal: Eq. 27 with sigma = -p for outward triangles.
  double orientation = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d s = dem::triangle_area_vector(t, mesh.nodes);
    const Eigen::Vector3d centre = (mesh.nodes[t[0]] + mesh.nodes[t[1]] + mesh.nodes[t[2]]) / 3.0;
    orientation += centre.x() * s.x() + centre.y() * s.y();
  }
  return dem::membrane_pressure_forces(mesh.triangles, mesh.nodes, orientation >= 0.0 ? -c.pressure : c.pressure);
}

double relative(double numeric, double reference) { return (numeric - reference) / std::abs(reference); }

}  // namespace

VerificationLoad parse_verification_load(const std::string& s) {
  if (s == "tension") return VerificationLoad::tension;
  if (s == "pressure") return VerificationLoad::pressure;
  if (s == "clamped-pressure") return VerificationLoad::clamped_pressure;
  throw Error("load = '" + s + "' is not a load case; allowed: tension, pressure, clamped-pressure");
}
MembraneModel parse_membrane_model(const std::string& s) {
  if (s == "ball") return MembraneModel::ball;
  if (s == "fem") return MembraneModel::fem;
  if (s == "shell") return MembraneModel::shell;
  throw Error("model = '" + s + "' is not a membrane model; allowed: ball, fem, shell");
}
BondLength parse_bond_length(const std::string& s) {
  if (s == "lattice") return BondLength::lattice;
  if (s == "nominal") return BondLength::nominal;
  throw Error("bond-length = '" + s + "' is not allowed; allowed: lattice, nominal");
}
std::string to_string(VerificationLoad l) {
  return l == VerificationLoad::tension ? "tension" : l == VerificationLoad::pressure ? "pressure" : "clamped-pressure";
}
std::string to_string(MembraneModel m) {
  return m == MembraneModel::ball ? "ball" : m == MembraneModel::fem ? "fem" : "shell";
}
std::string to_string(BondLength b) { return b == BondLength::lattice ? "lattice" : "nominal"; }
Restraint parse_restraint(const std::string& s) {
  if (s == "auto") return Restraint::automatic;
  if (s == "symmetry") return Restraint::symmetry;
  if (s == "minimal") return Restraint::minimal;
  throw Error("restraint = '" + s + "' is not allowed; allowed: auto, symmetry, minimal");
}
std::string to_string(Restraint r) {
  return r == Restraint::automatic ? "auto" : r == Restraint::symmetry ? "symmetry" : "minimal";
}

bool uses_area_term(const VerificationCase& c) {
  if (c.model != MembraneModel::ball) {
    if (c.area_term == dem::AreaTermMode::on)
      throw Error("area-term = on with model " + to_string(c.model) + ": only the ball model takes an area term (the " +
                  to_string(c.model) + " model's triangles are plane-stress elements already); use auto or off");
    return false;
  }
  const bool regular = c.mesh_file.empty() && c.bond_length == BondLength::lattice;
  return dem::resolve_area_term(c.area_term, c.poisson, regular, "area-term");
}

void validate(const VerificationCase& c) {
  if (c.model == MembraneModel::ball) {
    const bool area = uses_area_term(c);
    dem::validate_ball_membrane(c.youngs, c.poisson, c.thickness, area);
    if (area && c.end_bond_factor != 1.0)
      throw Error("end-bonds half with the area term: its bonds already take each triangle's share (a boundary bond "
                  "has one triangle); use --end-bonds full or --area-term off");
  } else {
    uses_area_term(c);
    fem::validate(fem::MembraneMaterial{c.youngs, c.poisson, c.thickness});
  }
  auto positive = [](const char* name, double v, const char* unit) {
    if (!std::isfinite(v) || v <= 0.0) {
      std::ostringstream msg;
      msg << name << " = " << v << " " << unit << " is invalid: it must be a finite number > 0";
      throw Error(msg.str());
    }
  };
  if (c.load == VerificationLoad::tension) {
    positive("force", c.force, "N");
  } else {
    positive("pressure", c.pressure, "Pa");
  }
  if (!(c.end_bond_factor > 0.0 && c.end_bond_factor <= 1.0)) {
    std::ostringstream msg;
    msg << "end-bond factor = " << c.end_bond_factor << " is outside (0, 1]";
    throw Error(msg.str());
  }
  if (c.mesh_file.empty()) {
    meshes::CylinderSpec spec = c.cylinder;
    spec.kind = meshes::MeshKind::hex;
    validate(spec);
  } else if (c.bond_length == BondLength::nominal) {
    throw Error("bond-length nominal builds its own hex lattice; it cannot be combined with --mesh");
  }
}

VerificationResult run_verification(const VerificationCase& c) {
  validate(c);
  const auto start = std::chrono::steady_clock::now();
  VerificationResult res;
  BuiltMesh built = build_mesh(c);
  res.mesh = std::move(built.mesh);
  const meshes::SurfaceMesh& mesh = res.mesh;
  const std::string what = c.mesh_file.empty() ? "hex cylinder" : "mesh '" + c.mesh_file + "'";
  res.geometry = meshes::measure_cylinder(mesh, what);
  const meshes::CylinderGeometry& g = res.geometry;
  res.nodes = static_cast<int>(mesh.nodes.size());
  res.actual_ratio = g.node_radius / (0.5 * g.mean_edge);
  const auto frames = meshes::cylindrical_frames(mesh);

  // Stiffness in the cylindrical node frames.
  linalg::SparseMatrix K;
  int b = 0;
  bool rotations_free = false;
  res.area_term = uses_area_term(c);
  if (c.model == MembraneModel::ball && res.area_term) {
    const auto terms = dem::make_area_terms(mesh.triangles, mesh.nodes, c.youngs, c.poisson, c.thickness);
    K = dem::area_term_network_stiffness(mesh, terms, frames);
    b = dem::ball_dofs_per_node;
    rotations_free = false;  // no shear springs: the rotations carry no energy
  } else if (c.model == MembraneModel::ball) {
    dem::BondNetworkParameters p;
    p.normal_stiffness = dem::normal_stiffness(c.youngs, c.poisson, c.thickness);
    p.shear_stiffness = dem::shear_stiffness(c.youngs, c.poisson, c.thickness);
    p.boundary_bond_factor = c.end_bond_factor;
    K = dem::bond_network_stiffness(mesh, p, frames);
    b = dem::ball_dofs_per_node;
    rotations_free = p.shear_stiffness > 0.0;
  } else {
    const fem::MembraneMaterial m{c.youngs, c.poisson, c.thickness};
    if (c.model == MembraneModel::fem) {
      K = fem::assemble_membrane_stiffness(mesh, m, frames);
      b = fem::membrane_dofs_per_node;
    } else {
      K = fem::assemble_shell_stiffness(mesh, m, frames);
      b = fem::shell_dofs_per_node;
    }
  }
  res.dofs = static_cast<int>(K.rows());
  // Ring-edge springs on u_r against the zig-zag mechanism (hex lattice, membrane models; see header).
  std::vector<std::array<int, 2>> ring_edges;
  const double ring_spring = c.youngs * c.thickness;
  if (c.mesh_file.empty() && c.model != MembraneModel::shell) {
    for (const meshes::Edge& e : meshes::unique_edges(mesh)) {
      if (std::abs(mesh.nodes[e.nodes[0]].z() - mesh.nodes[e.nodes[1]].z()) < 1e-9 * g.height) {
        ring_edges.push_back(e.nodes);
        for (int k : {int(radial), int(circumferential)}) {
          const int i = b * e.nodes[0] + k, j = b * e.nodes[1] + k;
          K.coeffRef(i, i) += ring_spring;
          K.coeffRef(j, j) += ring_spring;
          K.coeffRef(i, j) -= ring_spring;
          K.coeffRef(j, i) -= ring_spring;
        }
      }
    }
  }

  const std::vector<Eigen::Vector3d> loads = nodal_loads(c, mesh, g);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  double load_scale = 0.0;
  for (int i = 0; i < res.nodes; ++i) {
    f.segment<3>(b * i) = frames[i].transpose() * loads[i];
    load_scale = std::max(load_scale, loads[i].norm());
  }

  // Supports and symmetry restraints (see verification.hpp).
  std::vector<linalg::PrescribedDof> fixed;
  std::vector<char> is_symmetry;
  auto fix = [&](int node, int k, bool symmetry) {
    fixed.push_back({b * node + k, 0.0});
    is_symmetry.push_back(symmetry ? 1 : 0);
  };
  Restraint restraint = c.restraint;
  if (restraint == Restraint::automatic) restraint = c.mesh_file.empty() ? Restraint::symmetry : Restraint::minimal;
  res.restraint = restraint;
  if (c.load == VerificationLoad::clamped_pressure) {
    for (const auto* ring : {&g.bottom_ring, &g.top_ring})
      for (int v : *ring)
        for (int k = 0; k < (c.model == MembraneModel::shell ? b : 3); ++k) fix(v, k, false);
    if (restraint == Restraint::symmetry) {
      std::vector<char> clamped(res.nodes, 0);
      for (const auto* ring : {&g.bottom_ring, &g.top_ring})
        for (int v : *ring) clamped[v] = 1;
      for (int v = 0; v < res.nodes; ++v) {
        if (clamped[v]) continue;
        fix(v, circumferential, true);
        if (c.model == MembraneModel::ball && rotations_free) {
          fix(v, 3 + radial, true);
          fix(v, 3 + axial, true);
        }
        if (c.model == MembraneModel::shell) fix(v, 4, true);
      }
    }
  } else {
    if (restraint == Restraint::symmetry) {
      for (int v = 0; v < res.nodes; ++v) {
        fix(v, circumferential, true);
        if (c.model == MembraneModel::ball && rotations_free) {
          fix(v, 3 + radial, true);  // w_r, w_z flip sign under the mirror through the node
          fix(v, 3 + axial, true);
        }
        if (c.model == MembraneModel::shell) fix(v, 4, true);  // rotation about e_z
      }
    } else {
      for (const auto* ring : {&g.bottom_ring, &g.top_ring})
        for (int v : *ring) fix(v, circumferential, true);
    }
    if (c.load == VerificationLoad::tension) {
      for (int v : g.bottom_ring) fix(v, axial, false);
    } else {
      fix(g.bottom_ring.front(), axial, true);
    }
  }
  if (c.model == MembraneModel::ball && !rotations_free) {
    for (int v = 0; v < res.nodes; ++v)
      for (int k = 3; k < 6; ++k) fix(v, k, false);  // Ks = 0: rotations carry no energy
  }

  const auto solve_start = std::chrono::steady_clock::now();
  const auto assembled = std::chrono::steady_clock::now();
  res.extras.push_back({"assembly_seconds", std::chrono::duration<double>(assembled - start).count()});
  linalg::StaticSolution sol;
  try {
    sol = linalg::solve_static(K, f, fixed, linalg::Ordering::metis, b);
  } catch (const Error& e) {
    if (c.mesh_file.empty() || c.model == MembraneModel::shell) throw;
    throw Error(std::string(e.what()) + ". A membrane without bending on an irregular mesh keeps inextensional "
                "mechanisms that the end-ring restraints do not remove; use --model shell on this mesh, or the "
                "hex lattice (no --mesh)");
  }
  res.extras.push_back({"analyse_seconds", sol.analyse_seconds});
  res.extras.push_back({"factorize_seconds", sol.factorize_seconds});
  res.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count();
  res.residual = sol.residual;
  for (std::size_t k = 0; k < fixed.size(); ++k)
    if (is_symmetry[k]) res.symmetry_reaction = std::max(res.symmetry_reaction, std::abs(sol.reactions(static_cast<int>(k))));
  res.symmetry_reaction /= load_scale;

  double stabilisation = 0.0;
  for (const auto& e : ring_edges) {
    for (int k : {int(radial), int(circumferential)}) {
      const double d = sol.displacements(b * e[0] + k) - sol.displacements(b * e[1] + k);
      stabilisation = std::max(stabilisation, ring_spring * std::abs(d) / load_scale);
    }
  }
  res.extras.push_back({"ring_stabilisation_force", stabilisation});
  res.displacements.resize(res.nodes);
  for (int i = 0; i < res.nodes; ++i) res.displacements[i] = frames[i] * sol.displacements.segment<3>(b * i);
  res.profile = meshes::ring_profile(mesh, g, res.displacements);

  // Quantity of interest and closed forms for actual (measured) and requested dimensions.
  const double E = c.youngs, nu = c.poisson, t = c.thickness, R = c.cylinder.radius, H = c.cylinder.height;
  const double mid = g.bottom_z + 0.5 * g.height;
  double u_mid = 0.0, best = 1e300;
  for (std::size_t k = 0; k < res.profile.z.size(); ++k) {
    if (std::abs(res.profile.z[k] - mid) < best) {
      best = std::abs(res.profile.z[k] - mid);
      u_mid = res.profile.u_r[k];
    }
  }
  const double elongation = meshes::mean_axial_displacement(g.top_ring, res.displacements) -
                            meshes::mean_axial_displacement(g.bottom_ring, res.displacements);
  switch (c.load) {
    case VerificationLoad::tension:
      res.numeric = elongation;
      // The axial load is carried by the membrane's actual cross-section t x (ring perimeter).
      res.analytic = tension_elongation(c.force, g.height, E, g.perimeter_radius, t);
      res.analytic_nominal = tension_elongation(c.force, H, E, R, t);
      {
        const double eps_z = res.analytic / g.height;
        res.extras.push_back({"radial_displacement_mid", u_mid});
        res.extras.push_back({"radial_displacement_mid_analytic", -nu * eps_z * g.perimeter_radius});
      }
      break;
    case VerificationLoad::pressure: {
      res.numeric = u_mid;
      res.analytic = pressure_radial_displacement(c.pressure, g.perimeter_radius, E, t);
      res.analytic_nominal = pressure_radial_displacement(c.pressure, R, E, t);
      const double dl = pressure_elongation(c.pressure, g.perimeter_radius, g.height, E, nu, t);
      res.extras.push_back({"elongation", elongation});
      res.extras.push_back({"elongation_analytic", dl});
      res.extras.push_back({"elongation_rel_error", relative(elongation, dl)});
      break;
    }
    case VerificationLoad::clamped_pressure: {
      res.numeric = u_mid;
      const double z_mid = mid - g.bottom_z;
      res.analytic = clamped_shell_radial_displacement(z_mid, g.height, c.pressure, g.perimeter_radius, E, nu, t);
      res.analytic_nominal = clamped_shell_radial_displacement(0.5 * H, H, c.pressure, R, E, nu, t);
      const double free_end = pressure_radial_displacement(c.pressure, g.perimeter_radius, E, t);
      res.extras.push_back({"analytic_free_end", free_end});
      res.extras.push_back({"rel_error_free_end", relative(u_mid, free_end)});
      // Departure of the profile from thin-shell theory, relative to the membrane value w_inf.
      const double w_inf = clamped_shell_interior_displacement(g.height, c.pressure, g.perimeter_radius, E, nu, t);
      const double beta = shell_decay_rate(g.perimeter_radius, nu, t);
      double end_dep = 0.0, rms = 0.0, peak_shell = 0.0, peak_num = 0.0;
      for (std::size_t k = 0; k < res.profile.z.size(); ++k) {
        const double z = res.profile.z[k] - g.bottom_z;
        const double shell = clamped_shell_radial_displacement(z, g.height, c.pressure, g.perimeter_radius, E, nu, t);
        const double d = (res.profile.u_r[k] - shell) / w_inf;
        rms += d * d;
        if (std::min(z, g.height - z) <= 3.0 / beta) end_dep = std::max(end_dep, std::abs(d));
        peak_shell = std::max(peak_shell, shell);
        peak_num = std::max(peak_num, res.profile.u_r[k]);
      }
      res.extras.push_back({"shell_boundary_layer_length", 1.0 / beta});
      res.extras.push_back({"shell_interior_analytic", w_inf});
      res.extras.push_back({"end_departure_from_shell", end_dep});
      res.extras.push_back({"rms_departure_from_shell", std::sqrt(rms / std::max<std::size_t>(1, res.profile.z.size()))});
      res.extras.push_back({"peak_over_shell_peak", peak_num / peak_shell});
      break;
    }
  }
  res.rel_error = relative(res.numeric, res.analytic);
  res.rel_error_nominal = relative(res.numeric, res.analytic_nominal);
  res.extras.push_back({"area_term", res.area_term ? 1.0 : 0.0});
  res.extras.push_back({"symmetry_restraint_reaction", res.symmetry_reaction});
  res.extras.push_back({"solver_residual", res.residual});
  res.extras.push_back({"solve_seconds", res.solve_seconds});
  res.extras.push_back({"dofs", static_cast<double>(res.dofs)});
  res.extras.push_back({"actual_height", g.height});
  res.extras.push_back({"actual_node_radius", g.node_radius});
  res.extras.push_back({"actual_perimeter_radius", g.perimeter_radius});
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace flexmem::verification
