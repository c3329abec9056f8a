#pragma once
// Rigid walls: infinite planes and a cylinder touched from inside. Each moves with a
// prescribed velocity or is driven by a servo to a target stress (compression > 0).
#include <Eigen/Core>
#include <string>

namespace flexmem::dem {

// Drives a wall to a target compressive stress. Wall speed (along the wall normal into
// the particles, or -dR/dt for a cylinder) = G (target - measured), with the gain bounded
// for stability: a speed v changes the wall force within one step by (sum kn dt + sum cn) v
// (springs and dashpots of its contacts), so G = relaxation * area / (sum kn dt + sum cn)
// removes the fraction `relaxation` of the error per step; |speed| <= max_velocity.
// A wall that must keep moving (a cylinder following a dilating specimen at speed v) then lags
// by v / G = v (sum kn dt + sum cn) / (relaxation area) in stress. An integral term removes that
// lag: its speed grows by the proportional speed / integral_steps each step and is added to it.
// For a spring plant the error obeys (z - 1)^2 + relaxation (z - 1) + relaxation / integral_steps
// = 0, real roots (no overshoot) for integral_steps >= 4 / relaxation, the allowed range.
struct Servo {
  bool enabled = false;
  double target_stress = 0.0;   // Pa, >= 0
  double relaxation = 0.5;      // -, (0, 1]: fraction of the stress error removed per step (stability bound)
  double max_velocity = 0.1;    // m/s, > 0
  double integral_steps = 0.0;  // steps: time constant of the integral term; 0 = proportional only, else >= 4 / relaxation
  double integral_speed = 0.0;  // m/s, the integral term's speed so far (state, kept in checkpoints)
};

// Walls move by their velocity (or by editing point/radius); after changing a normal, an
// axis or an axis point, call DemSystem::invalidate_neighbours().
struct PlaneWall {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // m, a point on the plane
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     // unit normal, pointing to the particle side
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    // m/s, prescribed (servo overrides the normal part)
  int material = 0;             // contact parameters: DemSystem contact table (wall material, particle material)
  double area = 1.0;            // m^2, used to report stress (user keeps it current, e.g. platen area)
  Servo servo;
  bool enabled = true;          // a disabled wall touches nothing (e.g. the removed lateral wall)
};

struct CylinderWall {
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // unit axis direction
  double radius = 1.0;          // m, particles are inside
  double radial_velocity = 0.0; // m/s, dR/dt prescribed (servo overrides)
  double height = 1.0;          // m, contact height used to report stress (2 pi R h)
  int material = 0;
  Servo servo;
  bool enabled = true;
};

// What the particles do to one wall, measured in the last step.
struct WallLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, total force exerted by the particles on the wall
  double normal_force = 0.0;    // N, compressive (pushing the wall outward) > 0
  double stress = 0.0;          // Pa, normal_force / area (cylinder: / (2 pi R h))
  double stiffness = 0.0;       // N/m, sum of kn of the wall's contacts (servo gain bound)
  double damping = 0.0;         // N s/m, sum of normal dashpot coefficients of its contacts
  int contacts = 0;
};

// Throws flexmem::Error for a non-unit normal/axis, non-positive radius/area/height,
// or bad servo settings; `what` names the wall.
void validate(const PlaneWall& w, const std::string& what);
void validate(const CylinderWall& w, const std::string& what);

// The shortest integral time constant with real roots (above), steps.
inline double shortest_integral_steps(double relaxation) { return 4.0 / relaxation; }

// Servo speed toward the particles (m/s) for the next step (bounded-gain law above); advances
// the integral term (not while the speed limit holds, so it does not wind up).
double servo_speed(Servo& s, const WallLoad& load, double area, double dt);

}  // namespace flexmem::dem
