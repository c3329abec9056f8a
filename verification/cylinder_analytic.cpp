#include "verification/cylinder_analytic.hpp"

#include <cmath>

namespace flexmem::verification {

double tension_elongation(double F, double H, double E, double R, double t) {
  return F * H / (E * 2.0 * M_PI * R * t);  // Eq. 26
}

double pressure_radial_displacement(double p, double R, double E, double t) { return p * R * R / (E * t); }

double pressure_elongation(double p, double R, double H, double E, double nu, double t) {
  return -nu * p * R * H / (E * t);
}

double shell_decay_rate(double R, double nu, double t) {
  return std::pow(3.0 * (1.0 - nu * nu) / (R * R * t * t), 0.25);
}

double clamped_shell_interior_displacement(double H, double p, double R, double E, double nu, double t) {
  // Axial force from zero total elongation: N_z (1 - nu^2) H / (E t) = (nu / R) int w dz, with
  // int w dz = w_inf (H - 2 / beta) (each layer removes 1/beta); radial: w_inf = (p - nu N_z / R) R^2 / (E t).
  const double beta = shell_decay_rate(R, nu, t);
  return (1.0 - nu * nu) * p * R * R / (E * t) / (1.0 - 2.0 * nu * nu / (beta * H));
}

double clamped_shell_radial_displacement(double z, double H, double p, double R, double E, double nu, double t) {
  const double beta = shell_decay_rate(R, nu, t);
  const double w_inf = clamped_shell_interior_displacement(H, p, R, E, nu, t);
  auto layer = [beta](double x) { return std::exp(-beta * x) * (std::cos(beta * x) + std::sin(beta * x)); };
  return w_inf * (1.0 - layer(z) - layer(H - z));
}

}  // namespace flexmem::verification
