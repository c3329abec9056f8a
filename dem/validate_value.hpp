#pragma once
// Input checks shared by the parameter structs: throw flexmem::Error naming the value.
#include <cmath>
#include <sstream>
#include <string>

#include "meshes/error.hpp"

namespace flexmem::dem {

// "<what>: <name> = <value> <unit> must be <rule>"
[[noreturn]] inline void reject(const std::string& what, const char* name, double value,
                                const char* unit, const char* rule) {
  std::ostringstream s;
  s.precision(17);
  s << what << ": " << name << " = " << value << (unit[0] ? " " : "") << unit << " must be "
    << rule;
  throw Error(s.str());
}
inline void require_positive(const std::string& what, const char* name, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0.0)) reject(what, name, v, unit, "finite and > 0");
}
inline void require_non_negative(const std::string& what, const char* name, double v, const char* unit) {
  if (!std::isfinite(v) || !(v >= 0.0)) reject(what, name, v, unit, "finite and >= 0");
}
inline void require_ratio(const std::string& what, const char* name, double v) {
  if (!std::isfinite(v) || !(v >= 0.0 && v < 1.0)) reject(what, name, v, "", "in [0, 1)");
}

}  // namespace flexmem::dem
