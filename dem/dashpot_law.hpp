#pragma once
// The force of a linear contact dashpot for a velocity change, shared by the implicit correction
// of the engine's own dashpots (dem/system_dashpots.cpp) and of those to outside bodies (the FEM
// membrane's contacts): with rel the change of v_i - v_j and spin that of r_i w_i + r_j w_j, the
// force on i is -cn (rel . n) n - ct slip, slip = rel - (rel . n) n - spin x n, and its torque arm
// a = n x (-ct slip) (torque_i -= r_i a, as dem/contact_linear.hpp).
namespace flexmem::dem {

inline void dashpot_force(const double n[3], double cn, double ct, const double rel[3], const double spin[3], double f[3],
                          double a[3], double& normal) {
  const double vn = rel[0] * n[0] + rel[1] * n[1] + rel[2] * n[2];
  const double t[3] = {rel[0] - vn * n[0] - (spin[1] * n[2] - spin[2] * n[1]),
                       rel[1] - vn * n[1] - (spin[2] * n[0] - spin[0] * n[2]),
                       rel[2] - vn * n[2] - (spin[0] * n[1] - spin[1] * n[0])};
  const double g[3] = {-ct * t[0], -ct * t[1], -ct * t[2]};  // tangential force on i
  for (int d = 0; d < 3; ++d) f[d] = -cn * vn * n[d] + g[d];
  a[0] = n[1] * g[2] - n[2] * g[1];
  a[1] = n[2] * g[0] - n[0] * g[2];
  a[2] = n[0] * g[1] - n[1] * g[0];
  normal = -cn * vn;
}

}  // namespace flexmem::dem
