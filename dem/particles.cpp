#include "dem/particles.hpp"

namespace flexmem::dem {

int Particles::push_back(const Vec3& x, const Vec3& v, const Vec3& w, double r, double m,
                         double in, int mat) {
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(in);
  material.push_back(mat);
  fixity.push_back(0);
  prescribed_velocity.push_back(Vec3::Zero());
  prescribed_angular_velocity.push_back(Vec3::Zero());
  external_force.push_back(Vec3::Zero());
  external_torque.push_back(Vec3::Zero());
  return size() - 1;
}

}  // namespace flexmem::dem
