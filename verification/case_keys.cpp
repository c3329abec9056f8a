#include "verification/case_keys.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/validate_value.hpp"
#include "meshes/cylinder_spec.hpp"

namespace flexmem::verification {
namespace {

using Case = VerificationCase;

VerificationKey number(std::string key, std::string unit, std::string doc, double low, double high,
                       std::function<void(Case&, double)> set, std::function<double(const Case&)> get) {
  return {std::move(key), std::move(unit), std::move(doc), low, high, true, {}, std::move(set), {},
          [get](const Case& c) { return value_text(get(c)); }};
}
VerificationKey word(std::string key, std::string doc, std::vector<std::string> choices,
                     std::function<void(Case&, const std::string&)> set, std::function<std::string(const Case&)> get) {
  return {std::move(key), "", std::move(doc), 0, 0, false, std::move(choices), {}, std::move(set), std::move(get)};
}

std::vector<VerificationKey> make_keys() {
  const double big = 1e12;
  return {
      word("load", "load case", {"tension", "pressure", "clamped-pressure"},
           [](Case& c, const std::string& v) { c.load = parse_verification_load(v); },
           [](const Case& c) { return to_string(c.load); }),
      word("model", "membrane model", {"ball", "fem", "shell"}, [](Case& c, const std::string& v) { c.model = parse_membrane_model(v); },
           [](const Case& c) { return to_string(c.model); }),
      number("ratio", "-", "radius ratio R/r of the hex lattice", 0, 1e4, [](Case& c, double v) { c.cylinder.ratio = v; },
           [](const Case& c) { return c.cylinder.radius / meshes::requested_ball_radius(c.cylinder); }),
      number("radius", "m", "cylinder radius R", 0, 100, [](Case& c, double v) { c.cylinder.radius = v; },
           [](const Case& c) { return c.cylinder.radius; }),
      number("height", "m", "cylinder height H", 0, 100, [](Case& c, double v) { c.cylinder.height = v; },
           [](const Case& c) { return c.cylinder.height; }),
      number("youngs", "Pa", "Young's modulus E", 0, big, [](Case& c, double v) { c.youngs = v; },
           [](const Case& c) { return c.youngs; }),
      number("poisson", "-", "Poisson ratio (ball: <= 1/3 without the area term, any value with it)", -1, 0.5, [](Case& c, double v) { c.poisson = v; },
           [](const Case& c) { return c.poisson; }),
      number("thickness", "m", "membrane thickness t", 0, 10, [](Case& c, double v) { c.thickness = v; },
           [](const Case& c) { return c.thickness; }),
      number("force", "N", "axial force F for tension", 0, big, [](Case& c, double v) { c.force = v; },
           [](const Case& c) { return c.force; }),
      number("pressure", "Pa", "internal pressure p", 0, big, [](Case& c, double v) { c.pressure = v; },
           [](const Case& c) { return c.pressure; }),
      word("mesh", "cylinder surface mesh (.msh) instead of the hex lattice; empty = hex", {},
           [](Case& c, const std::string& v) { c.mesh_file = v; },
           [](const Case& c) { return c.mesh_file; }),
      word("bond_length", "lattice (equilateral, fitted) or nominal (rows at 2r bonds)", {"lattice", "nominal"},
           [](Case& c, const std::string& v) { c.bond_length = parse_bond_length(v); },
           [](const Case& c) { return to_string(c.bond_length); }),
      number("end_bond_factor", "-", "stiffness factor of the ball end-ring bonds (1 = every edge alike, 0.5 = half)", 0, 1,
             [](Case& c, double v) { c.end_bond_factor = v; },
           [](const Case& c) { return c.end_bond_factor; }),
      word("restraint", "zero-energy-mode restraints", {"auto", "symmetry", "minimal"},
           [](Case& c, const std::string& v) { c.restraint = parse_restraint(v); },
           [](const Case& c) { return to_string(c.restraint); }),
  };
}

std::string key_list() {
  std::string out;
  for (const VerificationKey& k : verification_keys()) out += (out.empty() ? "" : ", ") + k.key;
  return out;
}

}  // namespace

const std::vector<VerificationKey>& verification_keys() {
  static const std::vector<VerificationKey> keys = make_keys();  // immutable after construction
  return keys;
}

void set_verification_key(VerificationCase& c, const std::string& key, const std::string& value) {
  const std::string shown = "--set " + key + "=" + value + ": ";
  const auto& keys = verification_keys();
  const auto k = std::find_if(keys.begin(), keys.end(), [&](const VerificationKey& x) { return x.key == key; });
  if (k == keys.end()) throw Error(shown + "unknown key '" + key + "'; known keys: " + key_list());
  if (k->set_word) {
    if (!k->choices.empty() && std::find(k->choices.begin(), k->choices.end(), value) == k->choices.end()) {
      std::string allowed;
      for (const auto& ch : k->choices) allowed += (allowed.empty() ? "" : ", ") + ch;
      throw Error(shown + key + " = '" + value + "' is not allowed; use one of " + allowed + " (" + k->doc + ")");
    }
    k->set_word(c, value);
    return;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(v))
    throw Error(shown + "'" + value + "' is not a number; " + key + " takes a number in " + k->unit + " (" + k->doc + ")");
  if (!((k->low_open ? v > k->low : v >= k->low) && v <= k->high)) {
    throw Error(shown + key + " = " + value_text(v) + (k->unit == "-" ? "" : " " + k->unit) + " is outside " +
                (k->low_open ? "(" : "[") + value_text(k->low) + ", " + value_text(k->high) + "]: " + k->doc);
  }
  k->set_number(c, v);
}

std::string verification_case_text(const VerificationCase& c) {
  std::string out;
  for (const VerificationKey& k : verification_keys()) {
    std::string line = k.key + " = " + k.get(c);
    line += std::string(line.size() < 32 ? 32 - line.size() : 1, ' ') + "# " + (k.unit.empty() ? "" : k.unit + ", ") + k.doc + "\n";
    out += line;
  }
  return out;
}

void apply_verification_overrides(VerificationCase& c, const std::vector<std::string>& texts) {
  for (const std::string& t : texts) {
    const auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set " + t + ": expected key=value, for example --set thickness=0.6e-3");
    set_verification_key(c, t.substr(0, eq), t.substr(eq + 1));
  }
}

}  // namespace flexmem::verification
