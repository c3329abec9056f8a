#pragma once
// Small helpers shared by the triaxial driver and its lateral boundaries: number formatting for
// notes, the case file's linear contact law, the wall clock.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "dem/system.hpp"

namespace flexmem::triaxial::triaxial_detail {

using Clock = std::chrono::steady_clock;
inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr std::int64_t update_interval = 10;  // steps between radius-expansion and platen-capture updates

inline std::string fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

// The linear contact law of the case file's sections (specimen, walls, membrane).
inline dem::LinearContactParams linear_law(double normal_stiffness, double shear_stiffness, double friction, double damping_ratio) {
  dem::LinearContactParams p;
  p.normal_stiffness = normal_stiffness;   // N/m
  p.shear_stiffness = shear_stiffness;     // N/m
  p.friction = friction;
  p.normal_damping_ratio = p.shear_damping_ratio = damping_ratio;
  return p;
}

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace flexmem::triaxial::triaxial_detail
