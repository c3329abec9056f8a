#pragma once
// Closed-form linear-elastic answers for a thin cylindrical membrane / shell (SI units).
namespace flexmem::verification {

// Eq. 26: dl = F H / (E A), A = 2 pi R t.
double tension_elongation(double force, double height, double youngs, double radius, double thickness);

// Radial displacement under internal pressure, free ends: u_r = p R^2 / (E t).
double pressure_radial_displacement(double pressure, double radius, double youngs, double thickness);

// Axial change of length under internal pressure, free ends: dl = -nu p R H / (E t).
double pressure_elongation(double pressure, double radius, double height, double youngs, double poisson,
                           double thickness);

// Classical thin-shell (Timoshenko) radial displacement of a cylinder under internal pressure with
// both ends clamped (w = w' = 0, no axial motion) at z = 0 and z = H: the interior value w_inf
// times 1 - e^{-beta x}(cos beta x + sin beta x) from each end, beta^4 = 3 (1 - nu^2) / (R t)^2
// (layers superposed; exact for H >> 1/beta).
// w_inf = (1 - nu^2) p R^2 / (E t) / (1 - 2 nu^2 / (beta H)): the clamps keep the length, so the
// axial force nu-couples to the hoop strain, reduced by the two boundary layers.
double clamped_shell_interior_displacement(double height, double pressure, double radius, double youngs,
                                           double poisson, double thickness);
double clamped_shell_radial_displacement(double z, double height, double pressure, double radius, double youngs,
                                         double poisson, double thickness);

// beta of the bending boundary layer, 1/m.
double shell_decay_rate(double radius, double poisson, double thickness);

}  // namespace flexmem::verification
