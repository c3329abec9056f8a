#include "meshes/cylinder_spec.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/validate_value.hpp"

namespace flexmem::meshes {

double requested_ball_radius(const CylinderSpec& spec) {
  return spec.ball_radius ? *spec.ball_radius : spec.radius / spec.ratio;
}

void validate(const CylinderSpec& spec) {
  const char* what = "cylinder mesh";
  require_positive(what, "radius", spec.radius, "m");
  require_positive(what, "height", spec.height, "m");
  if (spec.ball_radius) {
    require_positive(what, "ball-radius", *spec.ball_radius, "m");
  } else {
    require_positive(what, "ratio", spec.ratio, "(R/r)");
  }
  require_non_negative(what, "extension", spec.extension, "m");
  if (spec.element_size) require_positive(what, "element-size", *spec.element_size, "m");
  const double r = requested_ball_radius(spec);
  // N = round(pi R / r) balls per ring (see hex_cylinder.cpp); a ring needs at least 6.
  const double balls = std::round(M_PI * spec.radius / r);
  if (spec.kind == MeshKind::hex && balls < 6.0) {
    std::ostringstream msg;
    msg << "ball radius " << r << " m (R/r = " << spec.radius / r << ") leaves " << balls
        << " balls per ring; at least 6 are needed, i.e. R/r >= " << 5.5 / M_PI;
    throw Error(msg.str());
  }
  if (spec.kind == MeshKind::hex && 2.0 * r > spec.height) {
    std::ostringstream msg;
    msg << "ball diameter " << 2.0 * r << " m exceeds height = " << spec.height << " m";
    throw Error(msg.str());
  }
}

MeshKind parse_mesh_kind(const std::string& text) {
  if (text == "hex") return MeshKind::hex;
  if (text == "unstructured") return MeshKind::unstructured;
  throw Error("kind = '" + text + "' is not a mesh kind; allowed: hex, unstructured");
}

}  // namespace flexmem::meshes
