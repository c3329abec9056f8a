#pragma once
// Input checks shared by the parameter structs of every layer: throw flexmem::Error naming the
// value, its unit and the allowed range.
#include <charconv>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace flexmem {

// Shortest text that reads back as the same double (0.49, not 0.48999999999999999).
inline std::string value_text(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

// "<what>: <name> = <value> <unit> must be <rule>"
[[noreturn]] inline void reject(const std::string& what, const char* name, double value,
                                const char* unit, const char* rule) {
  throw Error(what + ": " + name + " = " + value_text(value) + (unit[0] ? " " : "") + unit + " must be " + rule);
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

}  // namespace flexmem
