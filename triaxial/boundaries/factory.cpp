// The one place that reads test.boundary: its allowed values and the boundary each one makes.
#include <algorithm>

#include "core/error.hpp"
#include "triaxial/boundaries/ball_membrane.hpp"
#include "triaxial/boundaries/fem_membrane.hpp"
#include "triaxial/boundaries/rigid_wall.hpp"
#include "triaxial/lateral_boundary.hpp"

namespace flexmem::triaxial {

namespace {

struct Kind {
  std::string name;
  std::unique_ptr<LateralBoundary> (*make)(const BoundaryContext&);
};

template <class Boundary>
std::unique_ptr<LateralBoundary> make(const BoundaryContext& ctx) {
  return std::make_unique<Boundary>(ctx);
}

// In the order flexmem compare runs them.
const std::vector<Kind>& kinds() {
  static const std::vector<Kind> table = {
      {"rigid", make<RigidWall>},
      {"ball", make<BallMembrane>},
      {"fem", make<FemMembrane>},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& lateral_boundary_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Kind& k : kinds()) out.push_back(k.name);
    return out;
  }();
  return names;
}

std::unique_ptr<LateralBoundary> make_lateral_boundary(const BoundaryContext& ctx) {
  const std::string& name = ctx.c.test.boundary;
  const auto& table = kinds();
  const auto it = std::find_if(table.begin(), table.end(), [&](const Kind& k) { return k.name == name; });
  if (it == table.end()) {
    std::string allowed;
    for (const Kind& k : table) allowed += (allowed.empty() ? "\"" : ", \"") + k.name + "\"";
    throw Error(where(ctx.c, "test.boundary") + "test.boundary = \"" + name + "\" is not a lateral boundary; use one of " + allowed);
  }
  return it->make(ctx);
}

std::unique_ptr<LateralBoundary> make_consolidation_cell(const BoundaryContext& ctx) { return std::make_unique<RigidWall>(ctx); }

}  // namespace flexmem::triaxial
