#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>

#include "core/validate_value.hpp"

namespace flexmem::dem {
namespace {

void validate_unit(const std::string& what, const char* name, const Eigen::Vector3d& v) {
  if (!v.allFinite() || std::abs(v.norm() - 1.0) > 1e-12)
    reject(what, name, v.norm(), "(length)", "a finite unit vector (length 1 within 1e-12)");
}

void validate_servo(const Servo& s, const std::string& what) {
  require_non_negative(what, "servo.target_stress", s.target_stress, "Pa");
  if (!std::isfinite(s.relaxation) || !(s.relaxation > 0.0 && s.relaxation <= 1.0))
    reject(what, "servo.relaxation", s.relaxation, "", "in (0, 1] (stability bound of the gain)");
  require_positive(what, "servo.max_velocity", s.max_velocity, "m/s");
  const double shortest = shortest_integral_steps(s.relaxation);
  if (!std::isfinite(s.integral_steps) || !(s.integral_steps == 0.0 || s.integral_steps >= shortest))
    reject(what, "servo.integral_steps", s.integral_steps, "steps",
           ("0 (proportional only) or >= 4 / servo.relaxation = " + value_text(shortest)).c_str());
  if (!std::isfinite(s.integral_speed)) reject(what, "servo.integral_speed", s.integral_speed, "m/s", "finite");
}

}  // namespace

void validate(const PlaneWall& w, const std::string& what) {
  validate_unit(what, "normal", w.normal);
  if (!w.point.allFinite() || !w.velocity.allFinite())
    throw Error(what + ": point and velocity must be finite");
  require_positive(what, "area", w.area, "m^2");
  validate_servo(w.servo, what);
}

void validate(const CylinderWall& w, const std::string& what) {
  validate_unit(what, "axis", w.axis);
  if (!w.axis_point.allFinite()) throw Error(what + ": axis_point must be finite");
  require_positive(what, "radius", w.radius, "m");
  require_positive(what, "height", w.height, "m");
  if (!std::isfinite(w.radial_velocity))
    reject(what, "radial_velocity", w.radial_velocity, "m/s", "finite");
  validate_servo(w.servo, what);
}

double servo_speed(Servo& s, const WallLoad& load, double area, double dt) {
  const double error = s.target_stress - load.stress;  // > 0: push further into the particles
  const double response = load.stiffness * dt + load.damping;  // N/(m/s): force change per unit speed
  if (!(response > 0.0)) return error > 0.0 ? s.max_velocity : (error < 0.0 ? -s.max_velocity : 0.0);
  // Gain bound: one step removes the fraction `relaxation` of the stress error.
  const double proportional = s.relaxation * area / response * error;
  if (s.integral_steps > 0.0) {
    const double integral = s.integral_speed + proportional / s.integral_steps;
    if (std::abs(proportional + integral) <= s.max_velocity) s.integral_speed = integral;
  }
  return std::clamp(proportional + s.integral_speed, -s.max_velocity, s.max_velocity);
}

}  // namespace flexmem::dem
