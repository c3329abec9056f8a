// Logarithmic strains (Eqs. 30-31): hand values, additivity over increments, small-strain limit.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "triaxial/membrane_profile.hpp"
#include "triaxial/strains.hpp"

namespace flexmem::dem {}
using namespace flexmem::dem;
using namespace flexmem::triaxial;

TEST_CASE("triaxial strains: logarithmic, compression positive", "[triaxial_strains]") {
  CHECK(axial_strain(0.1, 0.09) == Approx(0.1053605156578263));  // ln(10/9)
  CHECK(volumetric_strain(1.0, 0.95) == Approx(0.05129329438755058));  // ln(1/0.95)
  CHECK(axial_strain(0.1, 0.11) < 0.0);  // extension is negative
  // Additive over increments, unlike engineering strain.
  CHECK(axial_strain(0.1, 0.08) == Approx(axial_strain(0.1, 0.09) + axial_strain(0.09, 0.08)));
  // Small strains: ln(H0/H) = dH/H0 + O(dH^2).
  CHECK(axial_strain(0.1, 0.1 - 1e-7) == Approx(1e-6).epsilon(1e-6));
  // 16 % log axial strain leaves H = H0 exp(-0.16) = 0.852144 H0.
  CHECK(height_at_axial_strain(0.1381, 0.16) == Approx(0.1381 * 0.8521437889662113));
  CHECK(axial_strain(0.1381, height_at_axial_strain(0.1381, 0.16)) == Approx(0.16));
  CHECK(deviator_stress(150e3, 50e3) == Approx(100e3));
  CHECK(mean_stress(150e3, 50e3) == Approx(250e3 / 3.0));
  CHECK_THROWS_AS(axial_strain(0.0, 0.1), flexmem::Error);
  CHECK_THROWS_AS(volumetric_strain(1.0, -1.0), flexmem::Error);
}

TEST_CASE("membrane profile: cylinder and barrel", "[membrane_profile]") {
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k <= 40; ++k)
    for (int j = 0; j < 12; ++j) {
      const double z = 0.1 * (k + 0.5) / 41.0, r = 0.02 * (1.0 + 0.1 * std::sin(M_PI * z / 0.1));
      x.emplace_back(r * std::cos(j * M_PI / 6), r * std::sin(j * M_PI / 6), z);
    }
  const auto p = membrane_profile(x, 0.0, 0.1, 5);
  REQUIRE(p.radius.size() == 5);
  CHECK(p.radius[2] > p.radius[0]);
  CHECK(p.radius[0] == Approx(p.radius[4]));
  // Middle bin holds z in [0.04, 0.06): rows with (k + 0.5) / 41 in [0.4, 0.6), i.e. k = 16..24.
  double mean = 0.0;
  for (int k = 16; k <= 24; ++k) mean += 0.02 * (1.0 + 0.1 * std::sin(M_PI * (k + 0.5) / 41.0)) / 9.0;
  CHECK(p.radius[2] == Approx(mean));
  CHECK(barrelling(p) > 0.0);
  std::vector<Eigen::Vector3d> straight;
  for (const auto& q : x) straight.emplace_back(0.02 * q.x() / std::hypot(q.x(), q.y()), 0.02 * q.y() / std::hypot(q.x(), q.y()), q.z());
  CHECK(barrelling(membrane_profile(straight, 0.0, 0.1, 5)) == Approx(0.0).margin(1e-12));
}
