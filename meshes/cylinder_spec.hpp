#pragma once
// What a user asks for: a cylinder surface of mid-surface radius R and height H,
// discretised by balls of radius r (hex lattice) or by a target element size.
#include <optional>
#include <string>

namespace flexmem::meshes {

enum class MeshKind { hex, unstructured };

struct CylinderSpec {
  double radius = 0.025;              // m, mid-surface radius R (ball centres lie on it)
  double height = 0.098;              // m, H between the bottom and top platen rings
  std::optional<double> ball_radius;  // m, r; when unset, r = R / ratio
  double ratio = 35.0;                // R / r, used when ball_radius is unset
  double extension = 0.0;             // m, membrane length beyond each platen (clamped bands)
  MeshKind kind = MeshKind::hex;
  std::optional<double> element_size;  // m, unstructured only; default 2 r
};

// Throws flexmem::Error naming the parameter, its value and the allowed range.
void validate(const CylinderSpec& spec);

double requested_ball_radius(const CylinderSpec& spec);

MeshKind parse_mesh_kind(const std::string& text);  // "hex" | "unstructured"

}  // namespace flexmem::meshes
