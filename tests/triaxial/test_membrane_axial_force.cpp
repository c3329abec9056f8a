// The membrane's axial force on the specimen, by hand on a few nodes.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "triaxial/membrane_axial_force.hpp"

using flexmem::triaxial::membrane_axial_force;
using Eigen::Vector3d;

TEST_CASE("membrane axial force: each half sums minus the specimen's force on its nodes", "[membrane_axial_force]") {
  // Four nodes around mid-height z = 0.05: two above (one exactly at it), two below. The specimen
  // pushes the upper nodes up by 0.3 and 0.2 N and the lower ones down by 0.4 N and up by 0.1 N;
  // radial parts do not count.
  const std::vector<Vector3d> nodes{{0.02, 0, 0.08}, {0, 0.02, 0.05}, {-0.02, 0, 0.01}, {0, -0.02, 0.03}};
  const std::vector<Vector3d> on_nodes{{5, 0, 0.3}, {0, 7, 0.2}, {-3, 0, -0.4}, {0, -1, 0.1}};
  const auto f = membrane_axial_force(nodes, on_nodes, 0.05);
  CHECK(f.upper == Approx(-0.5).margin(1e-15));  // the membrane pushes back: -(0.3 + 0.2)
  CHECK(f.lower == Approx(0.3).margin(1e-15));   // -(-0.4 + 0.1)
}

TEST_CASE("membrane axial force: no membrane gives NaN, mismatched lists are refused", "[membrane_axial_force]") {
  const auto none = membrane_axial_force({}, {}, 0.0);
  CHECK(std::isnan(none.upper));
  CHECK(std::isnan(none.lower));
  CHECK_THROWS_AS(membrane_axial_force({Vector3d::Zero()}, {}, 0.0), flexmem::Error);
}
