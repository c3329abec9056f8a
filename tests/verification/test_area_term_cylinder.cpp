// The ball membrane with the area term on cylinders: the same static solution as the CST on the
// same mesh (any nu; equilateral, isosceles or unstructured triangles), within 0.2 % of the closed forms at
// R/r = 10 with exact ends, and its input checks.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "meshes/msh_io.hpp"
#include "meshes/unstructured_cylinder.hpp"
#include "verification/cylinder_analytic.hpp"
#include "verification/load_cases.hpp"

using namespace flexmem;
using verification::MembraneModel;
using verification::VerificationLoad;

namespace {

verification::VerificationResult solve(VerificationLoad load, MembraneModel model, double nu,
                                       verification::BondLength bond = verification::BondLength::lattice) {
  verification::VerificationCase c;
  c.load = load;
  c.model = model;
  c.poisson = nu;
  c.cylinder.ratio = 10;
  c.bond_length = bond;
  if (model == MembraneModel::ball) c.area_term = dem::AreaTermMode::on;
  return verification::run_verification(c);
}

double elongation(const verification::VerificationResult& r) {
  for (const auto& [k, v] : r.extras)
    if (k == "elongation") return v;
  return std::nan("");
}

}  // namespace

TEST_CASE("area term: ball membrane equals the CST on the same hex lattice for any nu", "[verify][area_term]") {
  for (double nu : {-0.9, 0.0, 0.49}) {
    for (VerificationLoad load : {VerificationLoad::tension, VerificationLoad::pressure}) {
      const auto ball = solve(load, MembraneModel::ball, nu);
      const auto fem = solve(load, MembraneModel::fem, nu);
      INFO("nu " << nu << " " << verification::to_string(load));
      CHECK(ball.area_term);
      CHECK(ball.numeric == Approx(fem.numeric).epsilon(1e-9));
      if (load == VerificationLoad::pressure) CHECK(elongation(ball) == Approx(elongation(fem)).epsilon(1e-9));
      // Against the closed forms for the lattice's actual size: the faceting of the 31-gon costs
      // both models up to 0.21 % in tension at nu = 0.49 (docs/verification.md).
      const double R = ball.geometry.perimeter_radius, H = ball.geometry.height;
      const double expected = load == VerificationLoad::tension
                                  ? verification::tension_elongation(0.1, H, 1.25e6, R, 3e-4)
                                  : verification::pressure_radial_displacement(100.0, R, 1.25e6, 3e-4);
      CHECK(std::abs(ball.numeric / expected - 1.0) < 2.2e-3);
    }
  }
}

TEST_CASE("area term: ball equals the CST on a lattice of isosceles triangles (couplings on)", "[verify][area_term]") {
  for (double nu : {-0.5, 0.2, 0.45}) {
    const auto ball = solve(VerificationLoad::pressure, MembraneModel::ball, nu, verification::BondLength::nominal);
    const auto fem = solve(VerificationLoad::pressure, MembraneModel::fem, nu, verification::BondLength::nominal);
    INFO("nu " << nu);
    CHECK(ball.numeric == Approx(fem.numeric).epsilon(1e-9));
    CHECK(elongation(ball) == Approx(elongation(fem)).epsilon(1e-9));
  }
  // auto switches it on for a lattice that is not regular.
  verification::VerificationCase c;
  c.bond_length = verification::BondLength::nominal;
  CHECK(verification::uses_area_term(c));
  c.bond_length = verification::BondLength::lattice;
  CHECK(!verification::uses_area_term(c));
  c.poisson = 0.45;
  CHECK(verification::uses_area_term(c));
}

TEST_CASE("area term: verification input checks", "[verify][area_term]") {
  verification::VerificationCase c;
  c.model = MembraneModel::fem;
  c.area_term = dem::AreaTermMode::on;
  CHECK_THROWS_WITH(verification::validate(c), Catch::Contains("only the ball model takes an area term"));
  c.model = MembraneModel::ball;
  c.area_term = dem::AreaTermMode::off;
  c.poisson = 0.45;
  CHECK_THROWS_WITH(verification::validate(c), Catch::Contains("area-term = off with poisson = 0.45"));
  c.area_term = dem::AreaTermMode::on;
  c.poisson = 0.5;
  CHECK_THROWS_WITH(verification::validate(c), Catch::Contains("poisson = 0.5"));
  c.poisson = 0.2;
  c.end_bond_factor = 0.5;
  CHECK_THROWS_WITH(verification::validate(c), Catch::Contains("end-bonds half with the area term"));
}

TEST_CASE("area term: ball equals the CST on an unstructured gmsh mesh (element size 2r)", "[verify][area_term]") {
  meshes::CylinderSpec spec;
  spec.kind = meshes::MeshKind::unstructured;
  spec.ratio = 10;
  const std::string path = (std::filesystem::temp_directory_path() / "flexmem_area_term_unstructured.msh").string();
  meshes::write_msh(meshes::make_unstructured_cylinder(spec).mesh, path);
  // Without bending the irregular membrane keeps inextensional mechanisms (both models alike);
  // u_theta = 0 at every node removes them for both, so the comparison is the same problem.
  for (VerificationLoad load : {VerificationLoad::tension, VerificationLoad::pressure}) {
    verification::VerificationCase c;
    c.load = load;
    c.mesh_file = path;
    c.restraint = verification::Restraint::symmetry;
    c.poisson = 0.45;
    c.model = MembraneModel::fem;
    const auto fem = verification::run_verification(c);
    c.model = MembraneModel::ball;  // auto: the area term is on for a mesh file
    const auto ball = verification::run_verification(c);
    INFO(verification::to_string(load));
    CHECK(ball.area_term);
    CHECK(ball.numeric == Approx(fem.numeric).epsilon(1e-9));
  }
  std::filesystem::remove(path);
}
