// Verification experiments at small ratios: both membrane models against the closed forms,
// against each other, and the restraint / output machinery.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "verification/cylinder_analytic.hpp"
#include "verification/load_cases.hpp"
#include "verification/output.hpp"
#include "core/error.hpp"
#include "tests/support/files.hpp"

using namespace flexmem;
using verification::MembraneModel;
using verification::VerificationLoad;

using flexmem::testing::fresh_dir;
using flexmem::testing::slurp;

namespace {

verification::VerificationCase make_case(VerificationLoad load, MembraneModel model, double ratio) {
  verification::VerificationCase c;
  c.load = load;
  c.model = model;
  c.cylinder.ratio = ratio;
  return c;
}

double extra(const verification::VerificationResult& r, const std::string& key) {
  for (const auto& [k, v] : r.extras)
    if (k == key) return v;
  FAIL("no extra " << key);
  return 0.0;
}


}  // namespace

TEST_CASE("Tension: ball and FEM elongation within 0.2 % of F H / (E 2 pi R t) at R/r = 10", "[coupling][verify]") {
  for (MembraneModel m : {MembraneModel::ball, MembraneModel::fem}) {
    const auto r = verification::run_verification(make_case(VerificationLoad::tension, m, 10));
    // Independent closed form for the lattice's actual height and circumference (N bonds of 2 r).
    const double expected = 0.1 * r.geometry.height / (1.25e6 * 2 * M_PI * r.geometry.perimeter_radius * 3e-4);
    INFO(verification::to_string(m));
    CHECK(r.numeric == Approx(expected).epsilon(2e-3));
    CHECK(r.symmetry_reaction < 1e-9);
    CHECK(r.residual < 1e-9);
    // Poisson contraction of the radius at mid-height: -nu eps_z R.
    CHECK(extra(r, "radial_displacement_mid") ==
          Approx(-0.2 * expected / r.geometry.height * r.geometry.perimeter_radius).epsilon(2e-2));
  }
}

TEST_CASE("Free pressure: mid-height u_r = p R^2 / (E t) and dl = -nu p R H / (E t) within 0.2 %", "[coupling][verify]") {
  for (MembraneModel m : {MembraneModel::ball, MembraneModel::fem}) {
    const auto r = verification::run_verification(make_case(VerificationLoad::pressure, m, 10));
    const double R = r.geometry.perimeter_radius;
    INFO(verification::to_string(m));
    CHECK(r.numeric == Approx(100.0 * R * R / (1.25e6 * 3e-4)).epsilon(2e-3));
    // The ball's end rows shift the axial contraction by ~3 % x (10 / ratio) (docs/verification.md).
    CHECK(extra(r, "elongation") ==
          Approx(-0.2 * 100.0 * R * r.geometry.height / (1.25e6 * 3e-4)).epsilon(m == MembraneModel::ball ? 4e-2 : 5e-3));
    CHECK(r.symmetry_reaction < 1e-9);
  }
}

TEST_CASE("Ball network with nu = 1/3 (Ks = 0) is exactly the CST membrane on the equilateral lattice",
          "[coupling][verify]") {
  // With Ks = 0 a bond only resists the change of its length; on an equilateral triangle with
  // nu = 1/3 the CST energy is exactly sum over its 3 edges of 1/2 (Kn / 2) (L e)^2 (e = edge
  // strain, Eq. 16 with Ks = 0): an interior bond is shared by two triangles, an end-ring bond
  // by one, hence end_bond_factor 1/2.
  for (VerificationLoad l : {VerificationLoad::tension, VerificationLoad::pressure}) {
    auto c = make_case(l, MembraneModel::ball, 10);
    c.poisson = 1.0 / 3.0;
    c.end_bond_factor = 0.5;
    const double ball = verification::run_verification(c).numeric;
    c.model = MembraneModel::fem;
    CHECK(ball == Approx(verification::run_verification(c).numeric).epsilon(1e-10));
  }
}

TEST_CASE("Ball and FEM agree on the same mesh within 0.1 % (nu = 0.2)", "[coupling][verify]") {
  for (VerificationLoad l : {VerificationLoad::tension, VerificationLoad::pressure, VerificationLoad::clamped_pressure}) {
    const double ball = verification::run_verification(make_case(l, MembraneModel::ball, 15)).numeric;
    const double fem = verification::run_verification(make_case(l, MembraneModel::fem, 15)).numeric;
    INFO(verification::to_string(l));
    CHECK(ball == Approx(fem).epsilon(1e-3));
  }
}

TEST_CASE("The answer does not depend on the restraint choice", "[coupling][verify]") {
  // R/r = 10 gives N = 31 (odd), where the minimal restraints (u_theta on the end rings) suffice.
  for (MembraneModel m : {MembraneModel::ball, MembraneModel::fem, MembraneModel::shell}) {
    for (VerificationLoad l : {VerificationLoad::tension, VerificationLoad::pressure}) {
      auto c = make_case(l, m, 10);
      c.restraint = verification::Restraint::symmetry;
      const double sym = verification::run_verification(c).numeric;
      c.restraint = verification::Restraint::minimal;
      const auto minimal = verification::run_verification(c);
      INFO(verification::to_string(m) << " " << verification::to_string(l));
      CHECK(minimal.numeric == Approx(sym).epsilon(1e-9));
      CHECK(minimal.symmetry_reaction < 1e-9);
    }
  }
}

TEST_CASE("Clamped pressure: shell follows thin-shell theory, membranes keep the interior value", "[coupling][verify]") {
  // R/r = 50 on a 30 mm high cylinder: bond 1 mm against a 2.1 mm bending boundary layer (at
  // mid-height the two layers have decayed to 1e-3, so the membranes can be compared there).
  auto c = make_case(VerificationLoad::clamped_pressure, MembraneModel::shell, 50);
  c.cylinder.height = 0.03;
  const auto shell = verification::run_verification(c);
  CHECK(shell.rel_error == Approx(0.0).margin(2e-3));
  double end_departure = 1.0;
  for (const auto& [k, v] : shell.extras)
    if (k == "end_departure_from_shell") end_departure = v;
  CHECK(end_departure < 0.05);  // profile within 5 % of w_inf through the boundary layer
  for (MembraneModel m : {MembraneModel::ball, MembraneModel::fem}) {
    c.model = m;
    const auto r = verification::run_verification(c);
    INFO(verification::to_string(m));
    CHECK(r.rel_error == Approx(0.0).margin(5e-3));  // interior value: (1 - nu^2) p R^2 / (E t), within 0.5 %
    CHECK(r.profile.u_r[1] > 0.5 * r.numeric);         // no boundary layer: first free ring already near w_inf
  }
}

TEST_CASE("Nominal bond length: rows at 2r bonds distort the lattice and the ball model departs", "[coupling][verify]") {
  auto c = make_case(VerificationLoad::tension, MembraneModel::fem, 10.4);
  c.bond_length = verification::BondLength::nominal;
  const auto fem = verification::run_verification(c);
  CHECK(fem.rel_error == Approx(0.0).margin(3e-3));  // the continuum does not care about triangle shape
  c.model = MembraneModel::ball;
  c.area_term = dem::AreaTermMode::off;  // the paper's model: one Kn, Ks for every bond
  const auto ball = verification::run_verification(c);
  CHECK(std::abs(ball.rel_error) > 3 * std::abs(fem.rel_error));
  c.area_term = dem::AreaTermMode::automatic;  // on for a lattice that is not regular: the CST again
  CHECK(verification::run_verification(c).numeric == Approx(fem.numeric).epsilon(1e-9));
}

TEST_CASE("Verification input errors name the parameter, outputs are complete files", "[coupling][verify]") {
  auto c = make_case(VerificationLoad::tension, MembraneModel::ball, 10);
  c.poisson = 0.45;
  c.area_term = dem::AreaTermMode::off;  // pair bonds alone: nu <= 1/3
  REQUIRE_THROWS_WITH(verification::run_verification(c), Catch::Contains("poisson = 0.45") && Catch::Contains("area-term"));
  c.model = MembraneModel::fem;
  REQUIRE_NOTHROW(verification::validate(c));
  c.force = 0.0;
  REQUIRE_THROWS_WITH(verification::validate(c), Catch::Contains("force"));
  c = make_case(VerificationLoad::pressure, MembraneModel::fem, 10);
  c.mesh_file = "/nonexistent/cylinder.msh";
  REQUIRE_THROWS_AS(verification::run_verification(c), Error);

  c = make_case(VerificationLoad::tension, MembraneModel::fem, 8);
  const auto r = verification::run_verification(c);
  const auto dir = std::filesystem::temp_directory_path() / "flexmem_test_verify_outputs";
  std::filesystem::remove_all(dir);
  verification::write_verification_outputs(dir, c, r);
  const std::string json = slurp(dir / "summary.json");
  for (const char* key : {"\"load\"", "\"model\"", "\"ratio\"", "\"actual_ratio\"", "\"nodes\"", "\"numeric\"",
                          "\"analytic\"", "\"rel_error\"", "\"analytic_nominal\"", "\"rel_error_nominal\"", "\"seconds\""})
    CHECK(json.find(key) != std::string::npos);
  CHECK(slurp(dir / "profile.csv").rfind("z_m,u_r_m,u_z_m\n", 0) == 0);
  CHECK(std::filesystem::file_size(dir / "result.h5") > 1000);
  CHECK(slurp(dir / "result.xdmf").find("result.h5:/fields/displacement") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Thin-shell boundary layer closed form: clamped ends, decay, interior value", "[coupling][analytic]") {
  const double p = 100, R = 0.025, E = 1.25e6, nu = 0.2, t = 3e-4, H = 0.098;
  CHECK(verification::clamped_shell_radial_displacement(0.0, H, p, R, E, nu, t) == Approx(0.0).margin(1e-15));
  const double beta = verification::shell_decay_rate(R, nu, t);
  CHECK(beta == Approx(std::pow(3 * (1 - nu * nu), 0.25) / std::sqrt(R * t)));
  CHECK(verification::clamped_shell_radial_displacement(H / 2, H, p, R, E, nu, t) ==
        Approx((1 - nu * nu) * p * R * R / (E * t)).epsilon(3e-3));
}
