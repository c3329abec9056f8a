#include "bench/workloads.hpp"

#include <map>

#include "core/error.hpp"

namespace flexmem::bench {

BenchWorkload parse_bench_workload(const std::string& name) {
  if (name == "lattice") return BenchWorkload::lattice;
  if (name == "settle") return BenchWorkload::settle;
  throw Error("bench workload '" + name + "' is not one of: lattice, settle");
}

int default_bench_steps(BenchWorkload w) { return w == BenchWorkload::lattice ? 5000 : 20000; }

dem::DemSystem make_bench_system(BenchWorkload w, const io::ParticleData& data, int threads) {
  dem::DemConfig cfg;
  cfg.threads = threads;
  cfg.skin = 2.0e-4;  // LAMMPS 'neighbor 2.0e-4 bin', rebuilt when a particle moved skin/2
  if (w == BenchWorkload::settle) cfg.gravity = {0.0, 0.0, -9.81};
  dem::DemSystem sys(cfg);
  // One material per distinct density; the contact law is the same for all pairs.
  std::map<double, int> materials;
  for (double rho : data.density)
    if (!materials.count(rho)) materials[rho] = sys.add_material({rho, 1.0, 0.0});
  dem::LinearContactParams law;
  law.normal_stiffness = 2.0e6;  // N/m
  law.shear_stiffness = 1.0e6;   // N/m
  law.friction = 0.26;
  law.damping = dem::DampingForm::mass_proportional;  // gran/hooke: F = gamma_n meff vn
  law.normal_damping_rate = 6.18034e5;                // 1/s
  law.shear_damping_rate = 0.0;
  for (const auto& [ra, a] : materials)
    for (const auto& [rb, b] : materials) sys.set_contact(a, b, law);
  for (std::size_t k = 0; k < data.position.size(); ++k)
    sys.add_particle(data.position[k], data.radius[k], materials[data.density[k]], data.velocity[k],
                     data.angular_velocity[k]);
  // Walls: W1 at 5e-6 and 27 s - 5e-6; W2 the box [0, 27 a]; the wall material is material 0.
  const double lo = w == BenchWorkload::lattice ? 5.0e-6 : 0.0;
  const double hi = w == BenchWorkload::lattice ? 27 * 1.99e-3 - 5.0e-6 : 27 * 2.6e-3;
  for (int axis = 0; axis < 3; ++axis) {
    dem::PlaneWall low, high;
    low.point = Eigen::Vector3d::Zero();
    low.point[axis] = lo;
    low.normal = Eigen::Vector3d::Unit(axis);
    high.point = Eigen::Vector3d::Zero();
    high.point[axis] = hi;
    high.normal = -Eigen::Vector3d::Unit(axis);
    low.material = high.material = 0;
    low.area = high.area = (hi - lo) * (hi - lo);
    sys.add_plane_wall(low);
    sys.add_plane_wall(high);
  }
  return sys;
}

}  // namespace flexmem::bench
