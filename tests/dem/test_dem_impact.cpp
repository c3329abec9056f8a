// Two-sphere head-on impact against the closed-form linear spring-dashpot solution.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/dem_engine_fixtures.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

struct ImpactResult {
  double restitution;
  double duration;
};

// Spheres of radius r approach at +-v0 along x; measure exit speed and contact time.
ImpactResult collide(double beta, double dt_fraction) {
  const double r = 1e-3, rho = 2500.0, kn = 1e5, v0 = 0.1;
  LinearContactParams law = elastic_law(kn);
  law.normal_damping_ratio = beta;
  DemSystem sys = make_system(law, rho);
  sys.add_particle({-1.05 * r, 0, 0}, r, 0, {v0, 0, 0});
  sys.add_particle({1.05 * r, 0, 0}, r, 0, {-v0, 0, 0});
  const double meff = 0.5 * sphere_mass(r, rho);
  const double wn = std::sqrt(kn / meff);
  const double dt = dt_fraction / wn;
  double t_in = -1.0, t_out = -1.0;
  for (int s = 0; s < 1000000 && t_out < 0.0; ++s) {
    sys.step(dt);
    const bool touching = sys.pair_contact_count() > 0;
    if (touching && t_in < 0.0) t_in = sys.time();
    if (!touching && t_in >= 0.0) t_out = sys.time();
  }
  REQUIRE(t_out > 0.0);
  const auto& v = sys.particles().velocity;
  return {(v[1].x() - v[0].x()) / (2.0 * v0), t_out - t_in};
}

}  // namespace

TEST_CASE("head-on impact: restitution and contact duration of the viscous linear model", "[dem][impact]") {
  for (double beta : {0.0, 0.1, 0.3, 0.6}) {
    const ImpactResult res = collide(beta, 2e-3);
    // e = exp(-pi beta / sqrt(1 - beta^2)); tc = pi / (wn sqrt(1 - beta^2)), wn = sqrt(kn / meff)
    const double e = std::exp(-std::numbers::pi * beta / std::sqrt(1.0 - beta * beta));
    const double meff = 0.5 * sphere_mass(1e-3, 2500.0);
    const double tc = std::numbers::pi / (std::sqrt(1e5 / meff) * std::sqrt(1.0 - beta * beta));
    INFO("beta " << beta << " e " << res.restitution << " vs " << e << ", tc " << res.duration << " vs " << tc);
    // the dashpot sees the half-step velocity: O(wn dt) = 0.2 % error at beta = 0.6
    CHECK(res.restitution == Approx(e).epsilon(4e-3));
    // contact start/end are resolved to one step (dt = 2e-3 / wn): 0.2 % of tc
    CHECK(res.duration == Approx(tc).epsilon(3e-3));
  }
}

TEST_CASE("head-on impact: elastic collision conserves energy and momentum", "[dem][impact]") {
  const double r = 1e-3;
  DemSystem sys = make_system(elastic_law(1e5));
  sys.add_particle({-1.05 * r, 0, 0}, r, 0, {0.2, 0, 0});
  sys.add_particle({1.05 * r, 0, 0}, 0.5 * r, 0, {-0.1, 0, 0});  // unequal masses
  const double e0 = sys.kinetic_energy();
  const Eigen::Vector3d p0 = sys.linear_momentum();
  sys.run(80000, 5e-8);  // wn dt = 0.015
  REQUIRE(sys.pair_contact_count() == 0);
  INFO("kinetic energy " << sys.kinetic_energy() << " vs " << e0);
  CHECK(sys.kinetic_energy() == Approx(e0).epsilon(1e-4));
  CHECK((sys.linear_momentum() - p0).norm() <= 1e-12 * p0.norm() + 1e-20);
  // 1-D elastic collision: v1' = ((m1 - m2) v1 + 2 m2 v2) / (m1 + m2)
  const double m1 = sys.particles().mass[0], m2 = sys.particles().mass[1];
  const double v1 = ((m1 - m2) * 0.2 + 2.0 * m2 * -0.1) / (m1 + m2);
  CHECK(sys.particles().velocity[0].x() == Approx(v1).epsilon(1e-3));
}
