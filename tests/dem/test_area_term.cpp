// The ball membrane's area term (docs/area_term.md): lattice and per-triangle elasticity vs plane
// stress for any nu, forces = -dE/dx, momentum, energy drift of a bonded cylinder, the time step
// with area terms, bad input.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "dem/area_term.hpp"
#include "dem/membrane_stiffness.hpp"
#include "meshes/hex_cylinder.hpp"
#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem;
using namespace flexmem::dem;

namespace {

const double E = 1.25e6, t = 3e-4;
const std::vector<double> poissons = {-0.9, -0.5, 0.0, 0.2, 1.0 / 3.0, 0.45, 0.49};

double max_relative(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// Plane-stress C of one triangle from its 9 x 9 stiffness: the energy of the affine in-plane
// displacement u = eps . x (x in the plane spanned by e1, e2) is 1/2 A0 t eps.C.eps.
Eigen::Matrix3d triangle_elasticity(const TriangleStiffness& K, const std::array<Eigen::Vector3d, 3>& x,
                                    const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double area) {
  Eigen::Matrix<double, 9, 3> U;  // columns: eps11, eps22, gamma12
  for (int k = 0; k < 3; ++k) {
    const double a = (x[k] - x[0]).dot(e1), b = (x[k] - x[0]).dot(e2);
    U.block<3, 1>(3 * k, 0) = a * e1;
    U.block<3, 1>(3 * k, 1) = b * e2;
    U.block<3, 1>(3 * k, 2) = 0.5 * (b * e1 + a * e2);
  }
  return U.transpose() * K * U / (area * t);
}

// The balls of a hex cylinder (radius 0.9 x the ball radius: no contacts) with small random velocities
// (0.02 m/s per component), energy tracked.
DemSystem bonded_cylinder(const meshes::HexCylinder& hex, unsigned seed) {
  DemConfig cfg;
  cfg.track_energy = true;
  DemSystem sys = testing::make_system(testing::elastic_law(1e3), 1000.0, cfg);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& x : hex.mesh.nodes) sys.add_particle(x, 0.9 * hex.ball_radius, 0, 0.02 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
  return sys;
}

// The membrane's area terms at Poisson ratio nu; their pair-spring shares become the bonds.
std::vector<AreaTerm> add_area_term_bonds(DemSystem& sys, const meshes::HexCylinder& hex, double nu) {
  const std::vector<AreaTerm> terms = make_area_terms(hex.mesh.triangles, hex.mesh.nodes, E, nu, t);
  for (const EdgeSpring& s : edge_springs(terms)) {
    BondParams bp;
    bp.normal_stiffness = s.stiffness;
    const std::array<int, 2> edge[1] = {s.nodes};
    sys.add_bonds(edge, sys.add_bond_params(bp));
  }
  return terms;
}

}  // namespace

TEST_CASE("area term: hex lattice elasticity equals plane stress for every nu and orientation", "[dem][area_term]") {
  for (double nu : poissons) {
    const Eigen::Matrix3d C = plane_stress_elasticity(E, nu);
    for (double orientation : {0.0, 0.3, 1.1, 2.5}) {
      const Eigen::Matrix3d lattice =
          lattice_elasticity(area_model_normal_stiffness(E, nu, t), 0.0, t, 2e-3, orientation, area_stiffness(E, nu, t));
      INFO("nu " << nu << " orientation " << orientation);
      CHECK(max_relative(lattice, C) < 1e-13);
    }
  }
  // Without the area term the same bonds are the Cauchy lattice, nu = 1/3 whatever E says.
  const Eigen::Matrix3d cauchy = lattice_elasticity(area_model_normal_stiffness(E, 0.0, t), 0.0, t, 2e-3);
  CHECK(cauchy(0, 1) / cauchy(0, 0) == Approx(1.0 / 3.0).epsilon(1e-14));
}

TEST_CASE("area term: every triangle's stiffness is the CST's, any shape and orientation", "[dem][area_term]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int shape = 0; shape < 20; ++shape) {
    // A random triangle (acute, obtuse, slender), rotated and moved in 3D.
    const Eigen::Matrix3d R = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    const double L = 2e-3;
    const Eigen::Vector3d shift(u(rng), u(rng), u(rng));
    std::array<Eigen::Vector3d, 3> x = {shift, shift + R * Eigen::Vector3d(L * (1.0 + 0.5 * u(rng)), 0, 0),
                                        shift + R * Eigen::Vector3d(L * u(rng), L * (0.2 + 0.9 * std::abs(u(rng))), 0)};
    const std::vector<Eigen::Vector3d> nodes(x.begin(), x.end());
    const Eigen::Vector3d e1 = R.col(0), e2 = R.col(1);
    const double area = 0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm();
    for (double nu : poissons) {
      const std::vector<AreaTerm> terms = make_area_terms({{0, 1, 2}}, nodes, E, nu, t);
      const TriangleStiffness K = area_term_triangle_stiffness(terms[0], nodes);
      INFO("shape " << shape << " nu " << nu);
      CHECK(max_relative(triangle_elasticity(K, x, e1, e2, area), plane_stress_elasticity(E, nu)) < 1e-11);
      // Rigid motions (3 translations, 3 rotations) carry no energy.
      for (int k = 0; k < 6; ++k) {
        Eigen::Matrix<double, 9, 1> q;
        for (int n = 0; n < 3; ++n)
          q.segment<3>(3 * n) = k < 3 ? Eigen::Vector3d::Unit(k) : Eigen::Vector3d(Eigen::Vector3d::Unit(k - 3).cross(x[n]));
        CHECK((K * q).norm() <= 1e-9 * K.norm() * q.norm());
      }
    }
  }
}

TEST_CASE("area term: on an equilateral triangle it is pair springs plus the area term only", "[dem][area_term]") {
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {2e-3, 0, 0}, {1e-3, std::sqrt(3.0) * 1e-3, 0}};
  for (double nu : poissons) {
    const AreaTerm a = make_area_terms({{0, 1, 2}}, x, E, nu, t)[0];
    INFO("nu " << nu);
    // By hand: an interior bond (two triangles) has Kn = 2 E t / (sqrt(3) (1 + nu)); kA = E t (3 nu - 1) / (2 (1 - nu^2)).
    for (int k = 0; k < 3; ++k) {
      CHECK(2.0 * a.edge_stiffness[k] == Approx(2.0 * E * t / (std::sqrt(3.0) * (1.0 + nu))).epsilon(1e-13));
      CHECK(std::abs(a.coupling[k]) < 1e-13 * a.edge_stiffness[0]);
    }
    CHECK(a.area_stiffness == Approx(E * t * (3.0 * nu - 1.0) / (2.0 * (1.0 - nu * nu))).epsilon(1e-13).margin(1e-12));
  }
  // A boundary edge belongs to one triangle: half an interior bond.
  const std::vector<AreaTerm> two = make_area_terms({{0, 1, 2}, {1, 3, 2}}, {x[0], x[1], x[2], {3e-3, std::sqrt(3.0) * 1e-3, 0}}, E, 0.2, t);
  for (const EdgeSpring& s : edge_springs(two)) {
    const bool shared = s.nodes == std::array<int, 2>{1, 2};
    CHECK(s.stiffness == Approx(area_model_normal_stiffness(E, 0.2, t) * (shared ? 1.0 : 0.5)).epsilon(1e-13));
  }
}

TEST_CASE("area term: forces are -dE/dx, sum to zero and exert no net torque", "[dem][area_term]") {
  // Four distorted triangles (couplings non-zero), deformed well beyond the linear range.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double L = 2e-3;
  std::vector<Eigen::Vector3d> rest = {{0, 0, 0}, {L, 0, 0}, {0.3 * L, 0.8 * L, 0}, {1.4 * L, 1.1 * L, 0.2 * L}, {-0.6 * L, 0.9 * L, -0.3 * L}};
  const std::vector<std::array<int, 3>> tri = {{0, 1, 2}, {1, 3, 2}, {0, 2, 4}};
  for (double nu : {-0.5, 0.2, 0.49}) {
    const std::vector<AreaTerm> terms = make_area_terms(tri, rest, E, nu, t);
    std::vector<Eigen::Vector3d> x = rest;
    for (auto& p : x) p += 0.15 * L * Eigen::Vector3d(u(rng), u(rng), u(rng));
    std::vector<Eigen::Vector3d> f(x.size(), Eigen::Vector3d::Zero());
    add_area_term_forces(terms, x, f);
    double scale = 0.0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    for (std::size_t n = 0; n < x.size(); ++n) {
      scale = std::max(scale, f[n].norm());
      sum += f[n];
      torque += x[n].cross(f[n]);
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-7 * L;
        std::vector<Eigen::Vector3d> xp = x, xm = x;
        xp[n](k) += h;
        xm[n](k) -= h;
        const double dEdx = (area_term_energy(terms, xp) - area_term_energy(terms, xm)) / (2.0 * h);
        INFO("nu " << nu << " node " << n << " component " << k);
        CHECK(f[n](k) == Approx(-dEdx).margin(1e-6 * scale + 1e-12));
      }
    }
    REQUIRE(scale > 0.0);
    CHECK(sum.norm() < 1e-12 * scale);
    CHECK(torque.norm() < 1e-12 * scale * L);
  }
}

TEST_CASE("area term: undamped bonded cylinder conserves energy over 1e5 steps and momentum", "[dem][area_term][energy]") {
  meshes::CylinderSpec spec;
  spec.radius = 4e-3;
  spec.height = 8e-3;
  spec.ratio = 2.0;  // 6 balls per ring, a few rows: small and fast
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  for (double nu : {-0.5, 0.49}) {
    DemSystem sys = bonded_cylinder(hex, 17);
    const std::vector<AreaTerm> terms = add_area_term_bonds(sys, hex, nu);
    auto registration = sys.add_force_contributor(
        "membrane area term", [&terms](Particles& p, double) { add_area_term_forces(terms, p.position, p.force); });
    auto total = [&] {
      const EnergyBook e = sys.energy();
      return e.kinetic() + e.contact_spring + e.bond_spring + area_term_energy(terms, sys.particles().position);
    };
    sys.compute_forces();
    const double e0 = total();
    const Eigen::Vector3d p0 = sys.linear_momentum(), l0 = sys.angular_momentum();
    // Registered without its stiffness, the engine's estimate counts the bonds only; the area terms
    // (nu = 0.49: kA = 0.4 Kn) raise the highest frequency, so a small fraction (the test below
    // registers the stiffness and runs at the default fraction).
    const double dt = 0.02 * sys.critical_time_step();
    sys.run(100000, dt);
    const double drift = std::abs(total() - e0) / e0;
    INFO("nu " << nu << " relative energy drift " << drift << ", area energy " << area_term_energy(terms, sys.particles().position));
    CHECK(drift < 1e-4);
    CHECK(std::abs(area_term_energy(terms, sys.particles().position)) > 1e-3 * e0);  // the area term did work
    const double m = sys.particles().mass[0];
    CHECK((sys.linear_momentum() - p0).norm() <= 1e-10 * m * 0.02);
    CHECK((sys.angular_momentum() - l0).norm() <= 1e-10 * m * 0.02 * spec.radius);
  }
}

TEST_CASE("area term: the engine's time step counts it, and at 0.25 x that estimate an undamped cylinder keeps its energy",
          "[dem][area_term][time_step]") {
  meshes::CylinderSpec spec;
  spec.radius = 4e-3;
  spec.height = 8e-3;
  spec.ratio = 2.0;
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  const double nu = 0.49;  // latex: k_A = 0.4 Kn > 0, the area term stiffens the lattice
  DemSystem sys = bonded_cylinder(hex, 23);
  const std::vector<AreaTerm> terms = add_area_term_bonds(sys, hex, nu);
  const int n = static_cast<int>(hex.mesh.nodes.size());
  const double dt_bonds = sys.critical_time_step();  // the bonds alone
  const std::vector<double> node_stiffness = area_term_node_stiffness(terms, n);
  auto registration = sys.add_force_contributor(
      "membrane area term", [&terms](Particles& p, double) { add_area_term_forces(terms, p.position, p.force); }, 0,
      [&node_stiffness](const Particles&, std::vector<double>& k) {
        for (std::size_t i = 0; i < node_stiffness.size(); ++i) k[i] += node_stiffness[i];
      });
  const double dt_estimate = sys.critical_time_step();

  // Independent limit 2 / omega_max of the whole membrane energy (pair springs, couplings and area
  // terms: the CST's stiffness per triangle, tested above) with the balls' masses.
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (const AreaTerm& term : terms) {
    const TriangleStiffness Kt = area_term_triangle_stiffness(term, hex.mesh.nodes);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) K.block<3, 3>(3 * term.nodes[a], 3 * term.nodes[b]) += Kt.block<3, 3>(3 * a, 3 * b);
  }
  const double m = sys.particles().mass[0];  // every ball has the same radius
  const double omega_max = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K / m, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
  const double dt_limit = 2.0 / omega_max;
  INFO("estimate: bonds only " << dt_bonds << " s, with the area terms " << dt_estimate << " s; limit 2 / omega_max " << dt_limit << " s");
  CHECK(dt_bonds > dt_limit);      // the bonds alone put the estimate above the limit (by 0.2 % here)
  CHECK(dt_estimate < dt_bonds);   // the area terms are counted
  CHECK(dt_estimate <= dt_limit);  // and the estimate stays on the stable side (0.77 x the limit here)

  // Velocity Verlet on a mode omega conserves Q = v^2 + omega^2 x^2 (1 - (omega dt)^2 / 4) exactly, so the
  // mode's energy (v^2 + omega^2 x^2) / 2 stays within [Q / 2, Q / (2 (1 - a))], a = (omega dt)^2 / 4; for the
  // sum of modes |E(t) - E(0)| / E(0) <= a / (1 - a) with omega = omega_max: the bound for a linear membrane
  // (the velocities of 0.02 m/s strain it by ~1e-3, so the nonlinear part is far below it).
  const double fraction = 0.25;  // the default run.timestep_fraction
  const double dt = fraction * dt_estimate;
  const double a = 0.25 * (omega_max * dt) * (omega_max * dt);
  auto total = [&] {
    const EnergyBook e = sys.energy();
    return e.kinetic() + e.contact_spring + e.bond_spring + area_term_energy(terms, sys.particles().position);
  };
  sys.compute_forces();
  const double e0 = total();
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {  // 20 000 steps, ~ a thousand periods of the fastest mode
    sys.run(100, dt);
    worst = std::max(worst, std::abs(total() - e0) / e0);
  }
  INFO("largest relative energy change " << worst << ", bound a / (1 - a) = " << a / (1.0 - a));
  CHECK(worst < a / (1.0 - a));
  CHECK(std::abs(area_term_energy(terms, sys.particles().position)) > 1e-3 * e0);  // the area term did work
}

TEST_CASE("area term: bad input names the value", "[dem][area_term]") {
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {2e-3, 0, 0}, {1e-3, 1e-3, 0}};
  for (double nu : {0.5, -1.0, 0.7, std::nan("")}) {
    INFO(nu);
    CHECK_THROWS_WITH(make_area_terms({{0, 1, 2}}, x, E, nu, t), Catch::Contains("poisson") && Catch::Contains("(-1, 0.5)"));
  }
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {2e-3, 0, 0}, {4e-3, 0, 0}};
  CHECK_THROWS_WITH(make_area_terms({{0, 1, 2}}, line, E, 0.3, t), Catch::Contains("triangle 0") && Catch::Contains("degenerate"));
  CHECK_THROWS_WITH(resolve_area_term(AreaTermMode::off, 0.45, true, "membrane.area_term"),
                    Catch::Contains("membrane.area_term = off with poisson = 0.45"));
  CHECK_THROWS_WITH(parse_area_term_mode("yes", "membrane.area_term"), Catch::Contains("'yes'") && Catch::Contains("auto, on, off"));
  CHECK(resolve_area_term(AreaTermMode::automatic, 0.45, true, "k"));
  CHECK(!resolve_area_term(AreaTermMode::automatic, 0.2, true, "k"));
  CHECK(resolve_area_term(AreaTermMode::automatic, 0.2, false, "k"));
  CHECK_THROWS_WITH(validate_ball_membrane(E, 0.45, t), Catch::Contains("area term"));
  CHECK_NOTHROW(validate_ball_membrane(E, 0.45, t, true));
}
