// Where the explicit step becomes unstable, per ingredient of the triaxial test, as a fraction of
// the code's critical estimate: small systems run at increasing fractions (bisection) until the
// energy grows. Each onset is checked against an independent limit (closed form for pairs, the
// largest eigenvalue of an assembled M^-1 K for lattices and meshes), and the default
// run.timestep_fraction must stay below every onset the triaxial cases meet, with margin.
//
// Limits used (velocity Verlet = central differences; dashpots read the half-step velocity):
//   undamped mode:            dt_crit = 2 / omega
//   mode with damping ratio z: dt_crit = (2 / omega) (sqrt(1 + z^2) - z)   (Belytschko et al.,
//                              Nonlinear Finite Elements, §6.2; the 1-dof recurrence gives it too)
//   bonded pair, shear spring k_t at the contact point of spheres (I = 0.4 m r^2):
//     omega^2 = k_t (1/m_i + 1/m_j + r_i^2/I_i + r_j^2/I_j) = 3.5 k_t (1/m_i + 1/m_j),
//     above the per-dof estimate's 2.5 k_t (2/m) for equal spheres: onset 2 / sqrt(5.6) = 0.845.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "coupling/coupled_membrane_system.hpp"
#include "dem/membrane_stiffness.hpp"
#include "fem/dkt.hpp"
#include "fem/explicit_membrane.hpp"
#include "fem/membrane_material.hpp"
#include "fem/triangle_frame.hpp"
#include "fem/membrane_svk.hpp"
#include "tests/support/dem_engine_fixtures.hpp"
#include "tests/support/flat_meshes.hpp"
#include "triaxial/case.hpp"

using namespace flexmem;
using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

// The default fraction must stay this far below every onset (1 / 1.25 = 80 % of the onset):
// the packings of a run are stiffer than the small systems here in ways the estimate follows
// only at neighbour-list builds.
constexpr double margin = 1.25;

// The default fraction of each dashpot scheme (run.timestep_fraction = 0): a damped onset is checked
// against its own scheme's, an undamped one (no dashpots to read) against the larger of the two.
double default_fraction(const std::string& dashpots) {
  triaxial::RunParameters run;
  run.dashpots = dashpots;
  return triaxial::resolved_timestep_fraction(run);
}
double half_step_fraction() { return default_fraction("half_step"); }
double undamped_fraction() { return std::max(default_fraction("half_step"), default_fraction("implicit")); }

// Deterministic pseudo-random numbers in [-1, 1] (no std:: distributions: they differ between
// standard libraries).
double noise(int k) {
  const double s = std::sin(12.9898 * (k + 1) + 78.233) * 43758.5453;
  return 2.0 * (s - std::floor(s)) - 1.0;
}

// Runs `steps` steps at fraction f of the estimate; true when the energy grew past 1e4 x the
// start (a stable run stays within a bounded factor of it: ~1 / (1 - (f / f_crit)^2) near the limit).
using Trial = std::function<bool(double f)>;

// Bisection for the smallest unstable fraction in [lo, hi]; returns hi when hi is still stable.
double onset(const Trial& grows, double lo, double hi, double tol = 2e-3) {
  REQUIRE_FALSE(grows(lo));
  if (!grows(hi)) return hi;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (grows(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---- DEM: a system, its perturbation and the energy test
struct DemSetup {
  std::function<DemSystem()> build;  // in equilibrium, velocities set
  int steps = 4000;
};

bool dem_grows(const DemSetup& s, double f) {
  DemSystem sys = s.build();
  const double dt = f * sys.critical_time_step();
  const double e0 = sys.kinetic_energy();
  for (int k = 0; k < s.steps; ++k) {
    sys.step(dt);
    if (!(sys.kinetic_energy() < 1e4 * e0)) return true;
  }
  return false;
}

// Small random velocities and spins on every particle (amplitude << overlap: contacts stay linear).
void perturb(DemSystem& sys, double speed) {
  Particles& p = sys.particles();
  for (int i = 0; i < p.size(); ++i) {
    p.velocity[i] = speed * Vec3(noise(6 * i), noise(6 * i + 1), noise(6 * i + 2));
    p.angular_velocity[i] = speed / p.radius[i] * Vec3(noise(6 * i + 3), noise(6 * i + 4), noise(6 * i + 5));
  }
}

// ---- independent limit: largest eigenvalue of M^-1 K for springs at contact points
// Dofs per particle: 3 translations, 3 rotations. A link (i, j or a wall) with unit normal n (j to i)
// has normal stretch n.(u_i - u_j) and tangential slip P (u_i - u_j) + (r_i th_i + r_j th_j) x n... in
// the law's sign: slip = P (u_i - u_j) - (r_i th_i + r_j th_j) x n = P du + [n]x (r_i th_i + r_j th_j).
struct Link {
  int i, j;  // j < 0: a fixed wall
  Vec3 n;
  double kn, kt;
};

// sum over links of a_n bn^T bn + a_t bt^T bt: the stiffness (a = kn, kt) or the damping matrix
// (a = the dashpot coefficients) of the links.
using LinkCoefficients = std::function<std::array<double, 2>(const Link&)>;
Eigen::MatrixXd link_matrix(int n, const std::vector<double>& radius, const std::vector<Link>& links,
                            const LinkCoefficients& coefficients) {
  const int dofs = 6 * n;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dofs, dofs);
  for (const Link& l : links) {
    Eigen::Matrix3d N;  // N a = n x a
    N << 0, -l.n.z(), l.n.y(), l.n.z(), 0, -l.n.x(), -l.n.y(), l.n.x(), 0;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - l.n * l.n.transpose();
    Eigen::MatrixXd bn = Eigen::MatrixXd::Zero(1, dofs), bt = Eigen::MatrixXd::Zero(3, dofs);
    bn.block<1, 3>(0, 6 * l.i) = l.n.transpose();
    bt.block<3, 3>(0, 6 * l.i) = P;
    bt.block<3, 3>(0, 6 * l.i + 3) = radius[l.i] * N;
    if (l.j >= 0) {
      bn.block<1, 3>(0, 6 * l.j) = -l.n.transpose();
      bt.block<3, 3>(0, 6 * l.j) = -P;
      bt.block<3, 3>(0, 6 * l.j + 3) = radius[l.j] * N;
    }
    const std::array<double, 2> a = coefficients(l);
    K += a[0] * bn.transpose() * bn + a[1] * bt.transpose() * bt;
  }
  return K;
}

Eigen::VectorXd lumped_masses(const std::vector<double>& mass, const std::vector<double>& inertia) {
  Eigen::VectorXd M(6 * mass.size());
  for (std::size_t i = 0; i < mass.size(); ++i)
    for (int d = 0; d < 3; ++d) M[6 * i + d] = mass[i], M[6 * i + 3 + d] = inertia[i];
  return M;
}

double omega_max(const std::vector<double>& mass, const std::vector<double>& inertia, const std::vector<double>& radius,
                 const std::vector<Link>& links) {
  const Eigen::MatrixXd K = link_matrix(static_cast<int>(mass.size()), radius, links,
                                        [](const Link& l) { return std::array<double, 2>{l.kn, l.kt}; });
  const Eigen::VectorXd s = lumped_masses(mass, inertia).cwiseSqrt().cwiseInverse();  // M^-1/2
  const Eigen::MatrixXd A = s.asDiagonal() * K * s.asDiagonal();
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
}

// Spectral radius of one step of the linearised scheme, written out from its definition (not from the
// engine): state (u, v, F) at a full step, h = dt / 2,
//   v' = v + h M^-1 F,  u+ = u + dt v',  F+ = -K u+ - C v'   (dashpots at the half-step velocity)
//   implicit dashpots: dv = h (M + h diag C)^-1 F+,  F+ <- F+ - C dv   (one Jacobi sweep)
//   v+ = v' + h M^-1 F+.
// Stable while it is <= 1.
double step_spectral_radius(const Eigen::VectorXd& M, const Eigen::MatrixXd& K, const Eigen::MatrixXd& C, double dt,
                            bool implicit) {
  const int d = static_cast<int>(M.size());
  const double h = 0.5 * dt;
  const Eigen::VectorXd Mi = M.cwiseInverse();
  const Eigen::VectorXd jacobi = (M + h * C.diagonal()).cwiseInverse();
  Eigen::MatrixXd A(3 * d, 3 * d);
  for (int e = 0; e < 3 * d; ++e) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(3 * d);
    s[e] = 1.0;
    const Eigen::VectorXd vh = s.segment(d, d) + h * Mi.cwiseProduct(s.segment(2 * d, d));
    const Eigen::VectorXd u = s.segment(0, d) + dt * vh;
    Eigen::VectorXd F = -K * u - C * vh;
    if (implicit) F -= C * (h * jacobi.cwiseProduct(F));
    A.col(e) << u, vh + h * Mi.cwiseProduct(F), F;
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

// Smallest fraction of `estimate` in [lo, hi] at which the linearised scheme grows (bisection).
double scheme_onset(const Eigen::VectorXd& M, const Eigen::MatrixXd& K, const Eigen::MatrixXd& C, double estimate,
                    bool implicit, double lo, double hi) {
  auto grows = [&](double f) { return step_spectral_radius(M, K, C, f * estimate, implicit) > 1.0 + 1e-6; };  // a free spin reads ~1 + 1e-8
  REQUIRE_FALSE(grows(lo));
  if (!grows(hi)) return hi;
  while (hi - lo > 2e-3) {
    const double mid = 0.5 * (lo + hi);
    (grows(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double damped_factor(double z) { return std::sqrt(1.0 + z * z) - z; }

// Two spheres in a column between two walls, every contact at overlap delta (in equilibrium by
// symmetry; a free pair under dead loads would roll off itself), or a free pair joined by a bond.
// With `one`, a single sphere between the walls.
struct Column {
  double r1 = 3e-3, r2 = 3e-3, rho1 = 920.0, rho2 = 920.0;
  double kn = 2e6, kt = 1e6, beta = 0.0;
  bool bonded = false, one = false;
  bool implicit_dashpots = false;  // run.dashpots = "implicit"
};

DemSystem column_system(const Column& q, std::vector<Link>* links = nullptr) {
  DemConfig config;
  config.implicit_dashpots = q.implicit_dashpots;
  DemSystem sys(config);
  const int a = sys.add_material({q.rho1, 1.0, 0.0}), b = sys.add_material({q.rho2, 1.0, 0.0});
  LinearContactParams law = elastic_law(q.kn, q.kt, 1e3);  // mu large: no sliding
  law.normal_damping_ratio = law.shear_damping_ratio = q.beta;
  for (int x : {a, b})
    for (int y : {a, b}) sys.set_contact(x, y, law);
  const double delta = 1e-5;
  if (q.bonded) {
    sys.add_particle({0, 0, 0}, q.r1, a);
    sys.add_particle({q.r1 + q.r2 + 1e-4, 0, 0}, q.r2, b);  // apart: only the bond acts
    BondParams bp;
    bp.normal_stiffness = q.kn;
    bp.shear_stiffness = q.kt;
    const std::array<std::array<int, 2>, 1> e{{{0, 1}}};
    sys.add_bonds(e, sys.add_bond_params(bp));
  } else {
    sys.add_particle({0, 0, 0}, q.r1, a);
    const double right = q.one ? q.r1 - delta : q.r1 + q.r2 - delta + q.r2 - delta;
    if (!q.one) sys.add_particle({q.r1 + q.r2 - delta, 0, 0}, q.r2, b);
    PlaneWall w;
    w.material = a;
    w.normal = Vec3::UnitX();
    w.point = -(q.r1 - delta) * Vec3::UnitX();
    sys.add_plane_wall(w);
    w.material = q.one ? a : b;
    w.normal = -Vec3::UnitX();
    w.point = right * Vec3::UnitX();
    sys.add_plane_wall(w);
    if (links) {
      links->push_back({0, -1, Vec3::UnitX(), q.kn, q.kt});
      if (!q.one) links->push_back({1, 0, Vec3::UnitX(), q.kn, q.kt});
      links->push_back({q.one ? 0 : 1, -1, -Vec3::UnitX(), q.kn, q.kt});
    }
  }
  perturb(sys, 1e-10 * std::sqrt(q.kn / sphere_mass(q.r1, q.rho1)));  // amplitude ~1e-5 x overlap
  return sys;
}

// 2 / omega_max of the column from its assembled stiffness, as a fraction of the code's estimate.
double column_limit(const Column& q) {
  std::vector<Link> links;
  DemSystem sys = column_system(q, &links);
  const Particles& p = sys.particles();
  return 2.0 / omega_max(p.mass, p.inertia, p.radius, links) / sys.critical_time_step();
}

// The onset of the linearised scheme (step_spectral_radius) for the column, dashpots as set by q.
double column_scheme_onset(const Column& q, double lo) {
  std::vector<Link> links;
  DemSystem sys = column_system(q, &links);
  const Particles& p = sys.particles();
  const int n = p.size();
  const Eigen::MatrixXd K = link_matrix(n, p.radius, links, [](const Link& l) { return std::array<double, 2>{l.kn, l.kt}; });
  const Eigen::MatrixXd C = link_matrix(n, p.radius, links, [&](const Link& l) {
    const double meff = l.j >= 0 ? p.mass[l.i] * p.mass[l.j] / (p.mass[l.i] + p.mass[l.j]) : p.mass[l.i];
    return std::array<double, 2>{2 * q.beta * std::sqrt(meff * l.kn), 2 * q.beta * std::sqrt(meff * l.kt)};
  });
  return scheme_onset(lumped_masses(p.mass, p.inertia), K, C, sys.critical_time_step(), q.implicit_dashpots, lo, 1.0);
}

double column_onset(const Column& q, double lo) {
  return onset([&](double f) { return dem_grows({[&] { return column_system(q); }}, f); }, lo, 1.0);
}

// Closed-form onset of a bonded pair as a fraction of the code's estimate, written out by hand:
// estimate = min over particles of sqrt(2 m / kn), sqrt(2 m / kt), sqrt(2 I / (kt r^2)) (time_step.hpp).
double bonded_pair_closed_form(const Column& q) {
  const double m1 = sphere_mass(q.r1, q.rho1), m2 = sphere_mass(q.r2, q.rho2);
  double estimate = 1e300;
  for (double m : {m1, m2}) estimate = std::min({estimate, std::sqrt(2 * m / q.kn), std::sqrt(2 * m / q.kt), std::sqrt(0.8 * m / q.kt)});
  const double inv = 1.0 / m1 + 1.0 / m2;
  return std::min(2.0 / std::sqrt(q.kn * inv), 2.0 / std::sqrt(3.5 * q.kt * inv)) / estimate;
}

// Simple cubic block of n^3 equal spheres, every contact and the six walls at overlap delta (in
// equilibrium by symmetry), contacts of Table 2 (kn 2e6, kt 1e6) with damping ratio beta.
DemSystem cubic_block(int n, double beta, std::vector<Link>* links = nullptr, bool implicit_dashpots = false) {
  const double r = 3.5e-3, delta = 1e-5, s = 2 * r - delta;
  LinearContactParams law = elastic_law(2e6, 1e6, 1e3);
  law.normal_damping_ratio = law.shear_damping_ratio = beta;
  DemConfig config;
  config.implicit_dashpots = implicit_dashpots;
  DemSystem sys = make_system(law, 920.0, config);
  auto id = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) sys.add_particle({i * s, j * s, k * s}, r, 0);
  const double lo = -(r - delta), hi = (n - 1) * s + (r - delta);
  for (int d = 0; d < 3; ++d) {
    PlaneWall w;
    w.normal = Vec3::Unit(d);
    w.point = lo * Vec3::Unit(d);
    sys.add_plane_wall(w);
    w.normal = -Vec3::Unit(d);
    w.point = hi * Vec3::Unit(d);
    sys.add_plane_wall(w);
  }
  if (links) {
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = id(i, j, k), c[3] = {i, j, k};
          for (int d = 0; d < 3; ++d) {
            if (c[d] + 1 < n) links->push_back({id(i + (d == 0), j + (d == 1), k + (d == 2)), a, Vec3::Unit(d), 2e6, 1e6});
            if (c[d] == 0) links->push_back({a, -1, Vec3::Unit(d), 2e6, 1e6});
            if (c[d] == n - 1) links->push_back({a, -1, -Vec3::Unit(d), 2e6, 1e6});
          }
        }
  }
  perturb(sys, 1e-8);
  return sys;
}

// Undamped explicit membrane from the state `start` sets, 4000 steps at f x its estimate: does
// the energy pass 10^4 x its start?
template <class Start>
bool membrane_energy_grows(const meshes::SurfaceMesh& mesh, const fem::ExplicitMembraneParams& params, double f,
                           const Start& start) {
  fem::ExplicitMembrane mem(mesh, params);
  start(mem);
  const double dt = f * mem.critical_time_step();
  const double e0 = mem.kinetic_energy();
  mem.compute_forces();
  for (int k = 0; k < 4000; ++k) {
    mem.begin_step(dt);
    const double strain = mem.compute_forces();
    mem.end_step(dt);
    if (!(mem.kinetic_energy() + strain < 1e4 * e0)) return true;
  }
  return false;
}

// ---- spheres on the FEM membrane (sphere-triangle contacts), in the coupled loop
// Four spheres of the T1 specimen (r 3.5 mm, rho 2650, contacts kn 2e6 N/m, frictionless,
// damping ratio 0.5 as membrane.contact_*) between a top plane wall and a flat patch of the T1
// latex (E 1.25 MPa, nu 0.2, t 0.3 mm, node spacing 3.5 mm, the edge held, pre-stretched 2 %),
// each pressed 1e-9 m into both. The nodes' masses are scaled as the triaxial scales them (a node
// held by three contact springs keeps the spheres' own step, 5 % margin); loads equal to the first
// contact reactions, opposite, hold the membrane, so the start is in equilibrium, and small random
// velocities on spheres and nodes are the perturbation. The contact forces stay small against the
// tension (2e-3 N on 3.5 mm against 9 N/m): larger dead loads on the tilting triangles would make
// the patch buckle, an instability of the set-up at any step.
bool fem_contact_grows(bool implicit, double f) {
  const double r = 3.5e-3, delta = 1e-9, a = 3.5e-3, stretch = 0.02;
  const meshes::SurfaceMesh mesh = flexmem::testing::flat_lattice(9, 9, a);
  meshes::SurfaceMesh reference = mesh;  // pre-stretched: the tension gives the nodes their out-of-plane stiffness
  for (Vec3& x : reference.nodes) x /= 1.0 + stretch;
  DemConfig config;
  config.implicit_dashpots = implicit;
  config.threads = 1;
  DemSystem dem(config);
  const int mat = dem.add_material({2650.0, 1.0, 0.0});
  LinearContactParams law = elastic_law(2e6);
  law.normal_damping_ratio = 0.5;
  dem.set_contact(mat, mat, law);
  const Vec3 spots[4] = {{9.1e-3, 7.3e-3, 0}, {17.4e-3, 7.9e-3, 0}, {8.6e-3, 15.8e-3, 0}, {17.9e-3, 15.1e-3, 0}};
  for (const Vec3& s : spots) dem.add_particle(s + Vec3(0, 0, r - delta), r, mat);
  PlaneWall top;
  top.material = mat;
  top.normal = -Vec3::UnitZ();
  top.point = Vec3(0, 0, 2 * (r - delta));
  dem.add_plane_wall(top);
  const double dt_spheres = dem.critical_time_step();
  fem::ExplicitMembraneParams params;
  params.material = {1.25e6, 0.2, 3e-4};
  params.density = 1000.0;
  const fem::ExplicitMembrane unscaled(reference, params);
  const double lightest = *std::min_element(unscaled.masses().begin(), unscaled.masses().end());
  params.mass_scaling = std::max(1.0, 1.05 * dt_spheres * dt_spheres * 3.0 * 2e6 / (2.0 * lightest));
  fem::ExplicitMembrane membrane(reference, params);
  membrane.positions() = mesh.nodes;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i)
      if (i == 0 || j == 0 || i == 8 || j == 8) membrane.prescribe_velocity(j * 9 + i, Vec3::Zero());
  coupling::MembraneContactParams contact;
  contact.law = law;
  contact.skin = 2e-4;
  coupling::MembraneContacts contacts(mesh, contact, r);
  coupling::CoupledMembraneSystem coupled(dem, membrane, contacts);
  std::vector<Vec3> hold;
  coupled.set_membrane_loads([&](fem::ExplicitMembrane& m) {
    if (hold.empty()) hold = m.external_force();  // the first reactions, held from then on
    for (std::size_t k = 0; k < hold.size(); ++k) m.external_force()[k] -= hold[k];
  });
  const double dt = f * coupled.critical_time_step();
  coupled.step(1e-30);  // evaluates the first forces (the loads take their reactions), moves nothing
  REQUIRE(contacts.stats().contacts >= 4);
  perturb(dem, 1e-13 * std::sqrt(2e6 / dem.particles().mass[0]));  // amplitude ~1e-4 x overlap
  for (std::size_t k = 0; k < membrane.velocities().size(); ++k)
    if (!membrane.is_prescribed(static_cast<int>(k), 2))
      membrane.velocities()[k] = 1e-13 * std::sqrt(2e6 / dem.particles().mass[0]) * Vec3(noise(3 * k), noise(3 * k + 1), noise(3 * k + 2));
  auto kinetic = [&] { return dem.kinetic_energy() + membrane.kinetic_energy(); };
  const double e0 = kinetic();
  for (int k = 0; k < 4000; ++k) {
    coupled.step(dt);
    if (!(kinetic() < 1e4 * e0)) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("stability: one sphere between two walls, damped, against the closed form", "[triaxial][time_step][stability]") {
  // Normal springs only (kt = 0): omega^2 = 2 kn / m; each wall dashpot c = 2 beta sqrt(m kn) (m_eff = m
  // for a wall), so z = 2 c / (2 m omega) = beta sqrt(2); the estimate is sqrt(2 m / (2 kn)), so
  // onset = sqrt(2) (sqrt(1 + 2 beta^2) - beta sqrt(2)) = 0.732 at beta = 0.5 (undamped: sqrt(2) > 1).
  Column q;
  q.one = true, q.kt = 0.0, q.beta = 0.5;
  const double f = column_onset(q, 0.1);
  CHECK(f == Approx(std::sqrt(2.0) * damped_factor(0.5 * std::sqrt(2.0))).epsilon(0.01));
  CHECK(half_step_fraction() * margin < f);
  WARN("one sphere between walls, damping ratio 0.5: onset " << f << " x the estimate");
}

TEST_CASE("stability: particle contacts with rotation (two spheres between walls), against M^-1 K, and damped",
          "[triaxial][time_step][stability]") {
  // Table 2 contact (kn 2e6, kt 1e6 N/m, r 3 mm, 920 kg/m^3): the shear springs at the contact points
  // couple translation and rotation.
  Column q;
  const double f0 = column_onset(q, 0.2);
  CHECK(f0 == Approx(std::min(1.0, column_limit(q))).epsilon(0.01));
  // Damping ratio 0.5 (specimen.damping_ratio, normal and shear): measured.
  q.beta = 0.5;
  const double f1 = column_onset(q, 0.05);
  CHECK(f1 < f0);
  CHECK(half_step_fraction() * margin < f1);
  WARN("two spheres between walls: onset undamped " << f0 << " (2 / omega_max = " << column_limit(q) << "), damping ratio 0.5 " << f1
                                                      << " x the estimate");
}

TEST_CASE("stability: membrane ball - particle contact, against M^-1 K, and damped", "[triaxial][time_step][stability]") {
  // A membrane ball (r 1 mm, density raised 40x as membrane.auto_density does) on a particle
  // (r 3.5 mm) between walls: membrane.contact_* defaults (kn 2e6, kt 1e6, damping ratio 0.5).
  Column q;
  q.r1 = 1e-3, q.rho1 = 2000.0 * 40.0, q.r2 = 3.5e-3;
  const double f0 = column_onset(q, 0.2);
  CHECK(f0 == Approx(std::min(1.0, column_limit(q))).epsilon(0.01));
  q.beta = 0.5;
  const double f1 = column_onset(q, 0.05);
  CHECK(f1 < f0);
  CHECK(half_step_fraction() * margin < f1);
  WARN("membrane ball on a particle: onset undamped " << f0 << " (2 / omega_max = " << column_limit(q) << "), damping ratio 0.5 "
                                                       << f1 << " x the estimate");
}

TEST_CASE("stability: implicit dashpots on the damped columns (spheres, membrane ball on a particle), against the linear analysis",
          "[triaxial][time_step][stability]") {
  // The two damped columns above (damping ratio 0.5) with run.dashpots = "implicit": each engine
  // onset against the linearised scheme; the engine refuses a step above its estimate, so 1 reads as 1.
  Column spheres;
  spheres.beta = 0.5;
  Column ball = spheres;
  ball.r1 = 1e-3, ball.rho1 = 2000.0 * 40.0, ball.r2 = 3.5e-3;
  for (Column* q : {&spheres, &ball}) {
    const double half_step = column_onset(*q, 0.05);
    CHECK(half_step == Approx(column_scheme_onset(*q, 0.05)).epsilon(0.02));
    q->implicit_dashpots = true;
    const double implicit = column_onset(*q, 0.05);
    const double linear = column_scheme_onset(*q, 0.05);
    CHECK(implicit == Approx(linear).epsilon(0.02));
    CHECK(implicit > 1.5 * half_step);
    CHECK(default_fraction("implicit") * margin < implicit);
    WARN((q == &spheres ? "two spheres" : "membrane ball on a particle") << " between walls, damping ratio 0.5: onset "
         << half_step << " with dashpots at the half-step velocity, " << implicit << " implicit (linear analysis " << linear << ")");
  }
}

TEST_CASE("stability: spheres pressed into the FEM membrane, dashpots at the half step and implicit",
          "[triaxial][time_step][stability]") {
  // The sphere-triangle contacts' dashpots sit between a sphere and nodes far lighter than it:
  // at the half-step velocity they cap the step like the other damped contacts; implicit, they
  // join the sweep (coupling/membrane_contact_dashpots.cpp) and must allow the implicit default (0.65).
  const double half_step = onset([](double f) { return fem_contact_grows(false, f); }, 0.05, 1.0);
  const double implicit = onset([](double f) { return fem_contact_grows(true, f); }, 0.05, 1.0);
  CHECK(half_step_fraction() * margin < half_step);
  CHECK(default_fraction("implicit") * margin < implicit);
  WARN("spheres on the FEM membrane, damping ratio 0.5: onset " << half_step << " with dashpots at the half-step velocity, "
                                                                  << implicit << " implicit, x the coupled estimate");
}

TEST_CASE("stability: membrane bonds (pair and hexagonal patch), against the closed form and M^-1 K",
          "[triaxial][time_step][stability]") {
  // Bond stiffness of the T1 membrane (Eq. 25: E 1.25 MPa, nu 0.2, t 0.3 mm), ball r 1 mm, no bond
  // damping (membrane.damping_ratio = 0).
  const double kn = dem::normal_stiffness(1.25e6, 0.2, 0.3e-3), ks = dem::shear_stiffness(1.25e6, 0.2, 0.3e-3);
  Column q;
  q.bonded = true, q.r1 = q.r2 = 1e-3, q.rho1 = q.rho2 = 2000.0, q.kn = kn, q.kt = ks;
  const double f0 = column_onset(q, 0.2);
  // omega^2 = kn (2 / m) along the bond, 3.5 ks (2 / m) for the shear spring with the spins
  CHECK(f0 == Approx(std::min(1.0, bonded_pair_closed_form(q))).epsilon(0.01));
  CHECK(undamped_fraction() * margin < f0);
  // Hexagon of six balls around a seventh, bonded along the triangulation's 12 edges (touching,
  // spacing 2 r): the onset against 2 / omega_max of the assembled bond stiffness.
  const double r = 1e-3, m = sphere_mass(r, 2000.0);
  std::vector<Vec3> x{Vec3::Zero()};
  for (int k = 0; k < 6; ++k) x.push_back(2 * r * Vec3(std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3), 0.0));
  std::vector<std::array<int, 2>> edges;
  for (int k = 0; k < 6; ++k) edges.push_back({0, 1 + k}), edges.push_back({1 + k, 1 + (k + 1) % 6});
  std::vector<Link> links;
  for (const auto& e : edges) links.push_back({e[0], e[1], (x[e[0]] - x[e[1]]).normalized(), kn, ks});
  auto patch = [&] {
    DemSystem sys = make_system(elastic_law(2e6, 1e6), 2000.0);
    for (const Vec3& p : x) sys.add_particle(p, r, 0);
    BondParams bp;
    bp.normal_stiffness = kn, bp.shear_stiffness = ks;
    sys.add_bonds(edges, sys.add_bond_params(bp));
    perturb(sys, 1e-6);
    return sys;
  };
  const double estimate = patch().critical_time_step();
  const double exact = 2.0 / omega_max(std::vector<double>(7, m), std::vector<double>(7, 0.4 * m * r * r), std::vector<double>(7, r), links);
  const double f1 = onset([&](double f) { return dem_grows({patch}, f); }, 0.2, 1.0);
  CHECK(f1 == Approx(std::min(1.0, exact / estimate)).epsilon(0.01));
  CHECK(undamped_fraction() * margin < f1);
  WARN("bonded pair onset: " << f0 << ", hexagonal patch " << f1 << " (2 / omega_max = " << exact / estimate << ") x the estimate");
}

TEST_CASE("stability: contact lattice with rotation inside walls, against M^-1 K, and damped",
          "[triaxial][time_step][stability]") {
  // 3 x 3 x 3 simple cubic block in six walls: every sphere has six contacts (walls included).
  std::vector<Link> links;
  DemSystem probe = cubic_block(3, 0.0, &links);
  const double r = 3.5e-3, m = sphere_mass(r, 920.0), estimate = probe.critical_time_step();
  const double exact = 2.0 / omega_max(std::vector<double>(27, m), std::vector<double>(27, 0.4 * m * r * r), std::vector<double>(27, r), links);
  const double f0 = onset([&](double f) { return dem_grows({[] { return cubic_block(3, 0.0); }}, f); }, 0.2, 1.0);
  CHECK(f0 == Approx(std::min(1.0, exact / estimate)).epsilon(0.01));
  // Damping ratio 0.5 (specimen.damping_ratio): no closed form for the coupled modes; the run's
  // default must stay below the measured onset.
  const double f1 = onset([&](double f) { return dem_grows({[] { return cubic_block(3, 0.5); }}, f); }, 0.05, 1.0);
  CHECK(f1 < f0);
  CHECK(half_step_fraction() * margin < f1);
  WARN("cubic block onset: undamped " << f0 << " (2 / omega_max = " << exact / estimate << "), damping ratio 0.5 " << f1
                                      << " x the estimate");
}

TEST_CASE("stability: implicit dashpots lift the damped onset of the contact lattice, against the scheme's linear analysis",
          "[triaxial][time_step][stability]") {
  // The 3 x 3 x 3 block at damping ratio 0.5, dashpots at the half-step velocity and with the
  // implicit correction (run.dashpots = "implicit"): each engine onset against the spectral radius
  // of the linearised scheme on the assembled M, K and C (c = 2 beta sqrt(m_eff k), m_eff = m / 2
  // between two spheres, m against a wall).
  const double r = 3.5e-3, m = sphere_mass(r, 920.0), beta = 0.5;
  std::vector<Link> links;
  DemSystem probe = cubic_block(3, beta, &links);
  const double estimate = probe.critical_time_step();
  const std::vector<double> radius(27, r);
  const Eigen::VectorXd M = lumped_masses(std::vector<double>(27, m), std::vector<double>(27, 0.4 * m * r * r));
  const Eigen::MatrixXd K = link_matrix(27, radius, links, [](const Link& l) { return std::array<double, 2>{l.kn, l.kt}; });
  const Eigen::MatrixXd C = link_matrix(27, radius, links, [&](const Link& l) {
    const double meff = l.j >= 0 ? 0.5 * m : m;
    return std::array<double, 2>{2 * beta * std::sqrt(meff * l.kn), 2 * beta * std::sqrt(meff * l.kt)};
  });
  const double half_step = onset([&](double f) { return dem_grows({[] { return cubic_block(3, 0.5); }}, f); }, 0.05, 1.0);
  const double half_step_linear = scheme_onset(M, K, C, estimate, false, 0.05, 1.0);
  CHECK(half_step == Approx(half_step_linear).epsilon(0.02));
  const double implicit = onset([&](double f) { return dem_grows({[] { return cubic_block(3, 0.5, nullptr, true); }}, f); }, 0.05, 1.0);
  const double implicit_linear = scheme_onset(M, K, C, estimate, true, 0.05, 1.0);
  CHECK(implicit == Approx(implicit_linear).epsilon(0.02));
  CHECK(implicit > 2.5 * half_step);
  CHECK(default_fraction("implicit") * margin < implicit);  // 0.65 x 1.25 = 0.8125 below the one-sweep onset
  WARN("cubic block, damping ratio 0.5: onset with dashpots at the half-step velocity "
       << half_step << " (linear analysis " << half_step_linear << "), implicit dashpots " << implicit
       << " (linear analysis " << implicit_linear << ") x the estimate");
}

TEST_CASE("stability: FEM membrane (SVK triangles, lumped mass), against M^-1 K", "[triaxial][time_step][stability]") {
  // Flat triangular lattice, T1 membrane (E 1.25 MPa, nu 0.2, t 0.3 mm, 2000 kg/m^3), undamped, in-plane
  // random velocities (a flat unstressed membrane has no out-of-plane stiffness).
  const meshes::SurfaceMesh mesh = flexmem::testing::flat_lattice(6, 6, 2e-3);
  fem::ExplicitMembraneParams params;
  params.density = 2000.0;
  auto grows = [&](double f) {
    return membrane_energy_grows(mesh, params, f, [](fem::ExplicitMembrane& mem) {
      for (std::size_t k = 0; k < mem.velocities().size(); ++k)
        mem.velocities()[k] = 1e-6 * Eigen::Vector3d(noise(2 * k), noise(2 * k + 1), 0.0);
    });
  };
  // Independent limit: assembled tangent stiffness at the reference state, lumped masses rho t A / 3.
  const fem::ExplicitMembrane mem(mesh, params);
  const int dofs = 3 * static_cast<int>(mesh.nodes.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dofs, dofs);
  const Eigen::Matrix3d C = fem::plane_stress_matrix(params.material.youngs_modulus, params.material.poisson_ratio);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(dofs);
  for (const auto& t : mesh.triangles) {
    const std::array<Eigen::Vector3d, 3> x{mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]};
    const fem::SvkTriangle e = fem::make_svk_triangle(x[0], x[1], x[2]);
    const auto Ke = fem::svk_tangent(e, C, params.material.thickness, x);
    for (int a = 0; a < 3; ++a) {
      for (int d = 0; d < 3; ++d) mass[3 * t[a] + d] += params.density * params.material.thickness * e.reference_area / 3.0;
      for (int b = 0; b < 3; ++b) K.block<3, 3>(3 * t[a], 3 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
    }
  }
  const Eigen::VectorXd s = mass.cwiseSqrt().cwiseInverse();
  const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.asDiagonal() * K * s.asDiagonal(), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  const double exact = 2.0 / std::sqrt(lambda) / mem.critical_time_step();
  const double f0 = onset(grows, 0.2, 3.0);
  CHECK(f0 == Approx(exact).epsilon(0.01));
  CHECK(undamped_fraction() * margin < f0);
  WARN("SVK membrane onset: " << f0 << " (2 / omega_max = " << exact << ") x the estimate");
}

TEST_CASE("stability: FEM membrane with DKT bending (nodal rotations, rotary inertia), against M^-1 K",
          "[triaxial][time_step][stability]") {
  // Flat 6 x 6 lattice (spacing 2 mm), T1 membrane, undamped, random velocities and in-plane spins.
  // t = 0.3 mm: the rotary inertia keeps bending off the step (the SVK estimate sets it);
  // t = 3 mm (t > h): the plate's transverse modes are the fastest and the DKT bound sets it.
  const meshes::SurfaceMesh mesh = flexmem::testing::flat_lattice(6, 6, 2e-3);
  for (double thickness : {3e-4, 3e-3}) {
    fem::ExplicitMembraneParams params;
    params.density = 2000.0;
    params.material.thickness = thickness;
    params.bending = true;
    auto grows = [&](double f) {
      return membrane_energy_grows(mesh, params, f, [](fem::ExplicitMembrane& mem) {
        for (std::size_t k = 0; k < mem.velocities().size(); ++k) {
          mem.velocities()[k] = 1e-6 * Eigen::Vector3d(noise(5 * k), noise(5 * k + 1), noise(5 * k + 2));
          mem.spins()[k] = 1e-3 * Eigen::Vector3d(noise(5 * k + 3), noise(5 * k + 4), 0.0);
        }
      });
    };
    // Independent limit: SVK tangent plus the DKT stiffness (w = u_z, theta_x, theta_y in the element
    // axes) assembled on 6 dofs per node, lumped masses rho t A / 3 and the membrane's rotary inertias.
    const fem::ExplicitMembrane mem(mesh, params);
    const int n = static_cast<int>(mesh.nodes.size()), dofs = 6 * n;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dofs, dofs);
    const Eigen::Matrix3d C = fem::plane_stress_matrix(params.material.youngs_modulus, params.material.poisson_ratio);
    const Eigen::Matrix3d D = fem::bending_rigidity_matrix(params.material);
    Eigen::VectorXd mass = Eigen::VectorXd::Zero(dofs);
    for (const auto& t : mesh.triangles) {
      const std::array<Eigen::Vector3d, 3> x{mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]};
      const fem::SvkTriangle e = fem::make_svk_triangle(x[0], x[1], x[2]);
      const auto Ke = fem::svk_tangent(e, C, params.material.thickness, x);
      const fem::TriangleFrame frame = fem::make_triangle_frame(x[0], x[1], x[2]);
      const auto Kb = fem::dkt_stiffness(frame.xy, D);
      Eigen::Matrix<double, 9, 18> T = Eigen::Matrix<double, 9, 18>::Zero();  // element (w, th_x, th_y) from node (u, theta)
      for (int a = 0; a < 3; ++a) {
        T.block<1, 3>(3 * a, 6 * a) = frame.axes.row(2);
        T.block<2, 3>(3 * a + 1, 6 * a + 3) = frame.axes.topRows<2>();
      }
      const Eigen::Matrix<double, 18, 18> Kbn = T.transpose() * Kb * T;
      for (int a = 0; a < 3; ++a) {
        for (int d = 0; d < 3; ++d) mass[6 * t[a] + d] += params.density * params.material.thickness * e.reference_area / 3.0;
        for (int b = 0; b < 3; ++b) {
          K.block<3, 3>(6 * t[a], 6 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
          K.block<6, 6>(6 * t[a], 6 * t[b]) += Kbn.block<6, 6>(6 * a, 6 * b);
        }
      }
    }
    for (int i = 0; i < n; ++i) mass.segment<3>(6 * i + 3).setConstant(mem.rotary_inertias()[i]);
    const Eigen::VectorXd s = mass.cwiseSqrt().cwiseInverse();
    const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.asDiagonal() * K * s.asDiagonal(), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
    const double exact = 2.0 / std::sqrt(lambda) / mem.critical_time_step();
    fem::ExplicitMembraneParams membrane_only = params;
    membrane_only.bending = false;
    const double svk_step = fem::ExplicitMembrane(mesh, membrane_only).critical_time_step();
    const double f0 = onset(grows, 0.2, 3.0);
    CHECK(f0 == Approx(exact).epsilon(0.01));
    CHECK(undamped_fraction() * margin < f0);
    if (thickness < 1e-3) {
      CHECK(mem.critical_time_step() == svk_step);  // bending does not cut the step
    } else {
      CHECK(mem.critical_time_step() < 0.6 * svk_step);  // ... and sets it when it binds,
      CHECK(f0 >= 1.0);  // as an element-eigenvalue bound it is on the safe side of the assembled limit
    }
    WARN("SVK + DKT membrane, t " << thickness << " m: onset " << f0 << " (2 / omega_max = " << exact
                                  << ") x the estimate, which is " << mem.critical_time_step() / svk_step << " x the SVK estimate");
  }
}
