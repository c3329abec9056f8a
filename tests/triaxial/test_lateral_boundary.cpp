// The lateral boundaries behind one interface: the factory knows every name of test.boundary
// and refuses others naming the key, the value and the allowed values; a boundary's checkpoint
// state keeps its tables exactly and names what is missing.
#include <catch2/catch.hpp>
#include <string>

#include "core/error.hpp"
#include "dem/system.hpp"
#include "triaxial/boundary_state.hpp"
#include "triaxial/case.hpp"
#include "triaxial/lateral_boundary.hpp"

using namespace flexmem::triaxial;

TEST_CASE("lateral boundary: the factory makes every allowed boundary and refuses others", "[lateral_boundary]") {
  flexmem::dem::DemSystem engine;
  TriaxialCase c = default_triaxial_case();
  const BoundaryContext ctx{engine, c, TriaxialCell{}, [](const std::string&) {}};
  REQUIRE(lateral_boundary_names() == std::vector<std::string>{"rigid", "ball", "fem"});
  for (const std::string& name : lateral_boundary_names()) {
    c.test.boundary = name;
    CHECK(make_lateral_boundary(ctx) != nullptr);
  }
  c.test.boundary = "glass";
  CHECK_THROWS_WITH(make_lateral_boundary(ctx), Catch::Contains("test.boundary") && Catch::Contains("\"glass\"") &&
                                                    Catch::Contains("\"rigid\", \"ball\", \"fem\""));
  CHECK_THROWS_WITH(validate(c), Catch::Contains("test.boundary") && Catch::Contains("\"glass\""));  // the case file check agrees
}

TEST_CASE("lateral boundary: checkpoint state tables round trip and name what is missing", "[lateral_boundary]") {
  BoundaryState s;
  s.put("nodes", std::vector<Eigen::Vector3d>{{1.0, -2.0, 0.5}, {0.0, 3.25, -1e-9}});
  s.put("band", std::vector<int>{7, 0, 42});
  s.put("mass_scale", 27.5);
  CHECK(s.table("nodes", 3).values == std::vector<double>{1.0, -2.0, 0.5, 0.0, 3.25, -1e-9});
  CHECK(s.vectors("nodes")[1] == Eigen::Vector3d(0.0, 3.25, -1e-9));
  CHECK(s.integers("band") == std::vector<int>{7, 0, 42});
  CHECK(s.scalar("mass_scale") == 27.5);
  CHECK_THROWS_WITH(s.vectors("velocity"), Catch::Contains("'velocity'"));
  CHECK_THROWS_WITH(s.vectors("band"), Catch::Contains("'band'") && Catch::Contains("1 columns, not 3"));
  CHECK_THROWS_WITH(s.scalar("band"), Catch::Contains("not one number"));
}
