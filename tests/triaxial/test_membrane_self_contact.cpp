// membrane.self_contact: two non-bonded membrane balls (a fold touching itself) pressed together by
// the Eq. 27 load of one lattice cell. With the bonds' stiffness (the paper's contact-bond model) the
// overlap at sigma_3 = 100 kPa exceeds a ball radius, so a fold can be pushed through itself; with the
// membrane-particle stiffness it stays a fraction of a micrometre. Also: a run stored by a build
// before the key reads back as what that build ran.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/system.hpp"
#include "triaxial/case.hpp"
#include "triaxial/cell.hpp"

using namespace flexmem::triaxial;
using flexmem::dem::Vec3;

namespace {

struct Pressed {
  double overlap = 0.0;       // m, at rest
  double stiffness = 0.0;     // N/m, the law the case gave the membrane pair
  double ball_radius = 0.0;   // m
  double cell_load = 0.0;     // N, p (sqrt(3) / 2) (2 r)^2
};

// Ball A pressed onto ball B (fixed) by the pressure load of its hex cell, stepped to rest.
Pressed press_two_balls(const TriaxialCase& c) {
  flexmem::dem::DemConfig config;
  config.threads = 1;
  flexmem::dem::DemSystem d(config);
  TriaxialCell cell;  // specimen, platen, cylinder materials 0, 1, 2 as at generation
  for (int k = 0; k < 3; ++k) d.add_material({c.specimen.density, 1.0, 0.0});
  cell.mat_membrane = add_membrane_material(d, c, cell);
  Pressed out;
  out.ball_radius = membrane_ball_radius(c);
  const double r = out.ball_radius;
  out.cell_load = c.test.confining_stress * 0.5 * std::sqrt(3.0) * 4.0 * r * r;  // Eq. 27 on the cell area
  const int b = d.add_particle(Vec3::Zero(), r, cell.mat_membrane);
  const int a = d.add_particle(Vec3(0.0, 0.0, 2.0 * r), r, cell.mat_membrane);
  d.particles().fixity[b] = flexmem::dem::fix_all;
  const flexmem::dem::DemState state = d.get_state();
  out.stiffness = state.contact_table.at(cell.mat_membrane * state.contact_table_size + cell.mat_membrane).normal_stiffness;
  // The load ramped over many periods of the pair (a sudden load overshoots to twice the static overlap).
  const double dt = 0.1 * d.critical_time_step();
  const int ramp = 20000;
  for (int step = 0; step < 10 * ramp; ++step) {
    d.particles().external_force[a] = Vec3(0.0, 0.0, -out.cell_load * std::min(1.0, static_cast<double>(step) / ramp));
    d.step(dt);
    if (step > ramp && d.particles().velocity[a].norm() < 1e-9 * r / dt) break;
  }
  out.overlap = 2.0 * r - (d.particles().position[a] - d.particles().position[b]).norm();
  return out;
}

TriaxialCase t2_ball() {
  TriaxialCase c = default_triaxial_case();
  c.test.confining_stress = 1.0e5;  // Table 1, Test2
  c.specimen.diameter = 0.0707;
  c.specimen.height = 0.1382;
  c.membrane.local_damping = 0.3;   // brings the pressed ball to rest
  return c;
}

}  // namespace

TEST_CASE("membrane self-contact: the bonds' stiffness lets a fold sink past a ball radius at sigma_3 = 100 kPa", "[triaxial_case]") {
  TriaxialCase c = t2_ball();
  REQUIRE(c.membrane.young_modulus == 1.25e6);  // §6.1: E 1.25 MPa, nu 0.2, t 0.3 mm
  REQUIRE(c.membrane.poisson == 0.2);
  REQUIRE(c.membrane.thickness == 3.0e-4);

  SECTION("bond: Eq. 25 stiffness, overlap above r") {
    c.membrane.self_contact = "bond";
    const Pressed p = press_two_balls(c);
    // Eq. 25 by hand: Kn = E t / (sqrt(3) (1 - nu)) = 375 / (1.7321 x 0.8) = 270.6 N/m.
    CHECK(p.stiffness == Approx(270.63).epsilon(1e-4));
    // r = R / 35 ~ 1.03 mm, cell load 1e5 x 0.866 x 4 r^2 ~ 0.37 N: at rest F = Kn delta, delta ~ 1.37 mm.
    CHECK(p.overlap == Approx(p.cell_load / p.stiffness).epsilon(1e-3));
    CHECK(p.overlap > p.ball_radius);  // the centres closer than one radius: past the other layer's mid-plane
  }
  SECTION("particle: membrane.contact_normal_stiffness, overlap below 1e-3 r") {
    c.membrane.self_contact = "particle";
    const Pressed p = press_two_balls(c);
    CHECK(p.stiffness == c.membrane.contact_normal_stiffness);
    CHECK(p.overlap == Approx(p.cell_load / c.membrane.contact_normal_stiffness).epsilon(1e-3));
    CHECK(p.overlap < 1e-3 * p.ball_radius);
  }
}

TEST_CASE("membrane self-contact: the ball membrane's own key; a ball run stored before it reads back as bond", "[triaxial_case]") {
  TriaxialCase c = default_triaxial_case();
  CHECK(c.membrane.self_contact == "particle");
  c.membrane.self_contact = "bond";
  CHECK(boundary_case(c, "ball").membrane.self_contact == "bond");
  for (const char* other : {"rigid", "fem", ""}) CHECK(boundary_case(c, other).membrane.self_contact == "particle");

  // What an older build stored: every key it had, none of the new one.
  auto without_key = [](std::string toml) {
    const auto at = toml.find("self_contact = ");
    REQUIRE(at != std::string::npos);
    return toml.erase(at, toml.find('\n', at) - at + 1);
  };
  TriaxialCase ball = default_triaxial_case();
  ball.test.boundary = "ball";
  const std::string old_ball = without_key(to_toml(ball));
  CHECK(parse_triaxial_case(with_keys_of_older_builds(old_ball), "old").membrane.self_contact == "bond");
  TriaxialCase rigid = ball;
  rigid.test.boundary = "rigid";
  const std::string old_rigid = without_key(to_toml(rigid));
  CHECK(with_keys_of_older_builds(old_rigid) == old_rigid);  // the key drops out of a rigid run
  CHECK(with_keys_of_older_builds(to_toml(ball)) == to_toml(ball));  // a case that has it is kept
}
