#include "io/dem_state_file.hpp"

#include <cstdint>
#include <functional>
#include <type_traits>

#include "core/error.hpp"

namespace flexmem::io {
namespace {

using dem::Vec3;
using I64 = std::vector<std::int64_t>;
using F64 = std::vector<double>;

std::uint64_t u(std::size_t n) { return static_cast<std::uint64_t>(n); }

// Row-major table of `cols` values (double or int64) per item.
template <class V, class T>
void put_table(H5File& f, const std::string& path, const std::vector<T>& items, int cols,
               const std::function<void(const T&, V*)>& row) {
  std::vector<V> data(items.size() * cols);
  for (std::size_t k = 0; k < items.size(); ++k) row(items[k], data.data() + k * cols);
  f.write(path, data, {u(items.size()), u(cols)});
}
template <class T>
void put_rows(H5File& f, const std::string& path, const std::vector<T>& items, int cols,
              const std::function<void(const T&, double*)>& row) {
  put_table<double, T>(f, path, items, cols, row);
}
template <class T>
void put_ints(H5File& f, const std::string& path, const std::vector<T>& items, int cols,
              const std::function<void(const T&, std::int64_t*)>& row) {
  put_table<std::int64_t, T>(f, path, items, cols, row);
}
void put_vec3(H5File& f, const std::string& path, const std::vector<Vec3>& v) {
  put_rows<Vec3>(f, path, v, 3, [](const Vec3& x, double* r) { r[0] = x[0], r[1] = x[1], r[2] = x[2]; });
}

// A table written by put_table: its values and, in `rows`, how many rows of `cols` it has.
template <class V>
std::vector<V> get_table(const H5File& f, const std::string& path, std::size_t cols, std::size_t& rows) {
  if (!f.exists(path)) throw Error(f.path() + ": DEM checkpoint dataset '" + path + "' is missing");
  std::vector<V> d;
  if constexpr (std::is_same_v<V, double>) d = f.read_doubles(path);
  else d = f.read_int64(path);
  if (d.size() % cols != 0)
    throw Error(f.path() + ": dataset '" + path + "' has " + std::to_string(d.size()) +
                " values, not a multiple of " + std::to_string(cols));
  rows = d.size() / cols;
  return d;
}
F64 get_rows(const H5File& f, const std::string& path, std::size_t cols, std::size_t& rows) {
  return get_table<double>(f, path, cols, rows);
}
I64 get_ints(const H5File& f, const std::string& path, std::size_t cols, std::size_t& rows) {
  return get_table<std::int64_t>(f, path, cols, rows);
}
// Two tables of the same items, one of doubles and one of ints: checks that they agree in length
// and hands each item's two rows to `item`.
void for_each_item(const H5File& f, const std::string& doubles, std::size_t double_cols, const std::string& ints,
                   std::size_t int_cols, const std::function<void(const double*, const std::int64_t*)>& item) {
  std::size_t rows = 0, int_rows = 0;
  const F64 d = get_rows(f, doubles, double_cols, rows);
  const I64 i = get_ints(f, ints, int_cols, int_rows);
  if (rows != int_rows) throw Error(f.path() + ": '" + doubles + "' and '" + ints + "' disagree in length");
  for (std::size_t k = 0; k < rows; ++k) item(d.data() + k * double_cols, i.data() + k * int_cols);
}
std::vector<Vec3> get_vec3(const H5File& f, const std::string& path, std::size_t expected) {
  std::size_t rows = 0;
  const F64 d = get_rows(f, path, 3, rows);
  if (rows != expected)
    throw Error(f.path() + ": dataset '" + path + "' has " + std::to_string(rows) + " rows, expected " +
                std::to_string(expected));
  std::vector<Vec3> v(rows);
  for (std::size_t k = 0; k < rows; ++k) v[k] = {d[3 * k], d[3 * k + 1], d[3 * k + 2]};
  return v;
}

void servo_row(const dem::Servo& s, double* r) {
  r[0] = s.target_stress, r[1] = s.relaxation, r[2] = s.max_velocity;
}
dem::Servo servo_from(const double* r, std::int64_t enabled) {
  dem::Servo s;
  s.enabled = enabled != 0;
  s.target_stress = r[0], s.relaxation = r[1], s.max_velocity = r[2];
  return s;
}
// Walls: `cols` values each (the geometry, then the servo's three), ints material, enabled, servo enabled,
// and the servo's integral term (time constant, speed so far).
template <class Wall>
void put_walls(H5File& f, const std::string& path, const std::vector<Wall>& walls, int cols,
               const std::function<void(const Wall&, double*)>& geometry) {
  put_rows<Wall>(f, path + "/values", walls, cols, [&](const Wall& w, double* r) {
    geometry(w, r);
    servo_row(w.servo, r + cols - 3);
  });
  put_ints<Wall>(f, path + "/ints", walls, 3, [](const Wall& w, std::int64_t* r) {
    r[0] = w.material, r[1] = w.enabled ? 1 : 0, r[2] = w.servo.enabled ? 1 : 0;
  });
  put_rows<Wall>(f, path + "/servo_integral", walls, 2, [](const Wall& w, double* r) {
    r[0] = w.servo.integral_steps, r[1] = w.servo.integral_speed;
  });
}
template <class Wall>
std::vector<Wall> get_walls(const H5File& f, const std::string& path, std::size_t cols,
                            const std::function<void(const double*, Wall&)>& geometry) {
  std::vector<Wall> walls;
  for_each_item(f, path + "/values", cols, path + "/ints", 3, [&](const double* r, const std::int64_t* i) {
    Wall w;
    geometry(r, w);
    w.servo = servo_from(r + cols - 3, i[2]);
    w.material = static_cast<int>(i[0]), w.enabled = i[1] != 0;
    walls.push_back(w);
  });
  if (f.exists(path + "/servo_integral")) {  // absent in state files before the servo's integral term
    std::size_t rows = 0;
    const F64 d = get_rows(f, path + "/servo_integral", 2, rows);
    if (rows != walls.size()) throw Error(f.path() + ": '" + path + "/servo_integral' disagrees in length with the walls");
    for (std::size_t k = 0; k < rows; ++k) walls[k].servo.integral_steps = d[2 * k], walls[k].servo.integral_speed = d[2 * k + 1];
  }
  return walls;
}

void load_row(const dem::WallLoad& l, double* r) {
  r[0] = l.force[0], r[1] = l.force[1], r[2] = l.force[2], r[3] = l.normal_force, r[4] = l.stress,
  r[5] = l.stiffness, r[6] = l.damping, r[7] = l.contacts;
}
dem::WallLoad load_from(const double* r) {
  dem::WallLoad l;
  l.force = {r[0], r[1], r[2]};
  l.normal_force = r[3], l.stress = r[4], l.stiffness = r[5], l.damping = r[6];
  l.contacts = static_cast<int>(r[7]);
  return l;
}

constexpr int energy_fields = 10;
void energy_row(const dem::EnergyBook& e, double* r) {
  const double v[energy_fields] = {e.kinetic_translation, e.kinetic_rotation, e.contact_spring, e.bond_spring,
                                   e.dissipated_viscous,  e.dissipated_friction, e.dissipated_local,
                                   e.work_gravity,        e.work_external,      e.work_walls};
  std::copy(v, v + energy_fields, r);
}

}  // namespace

void write_dem_state(H5File& f, const std::string& g, const dem::DemState& s) {
  const std::string p = g + "/";
  const dem::DemConfig& c = s.config;
  f.write(p + "config/vectors", F64{c.gravity[0], c.gravity[1], c.gravity[2], c.radial_axis_point[0],
                                    c.radial_axis_point[1], c.radial_axis_point[2], c.radial_axis[0],
                                    c.radial_axis[1], c.radial_axis[2], c.skin});
  f.write(p + "config/ints", I64{c.threads, c.track_energy ? 1 : 0});
  f.write(p + "config/implicit_dashpots", I64{c.implicit_dashpots ? 1 : 0});
  f.write(p + "clock", F64{s.time, s.skin});
  f.write(p + "counters", I64{s.step, s.forces_current ? 1 : 0, s.contact_table_size});
  const dem::Particles& q = s.particles;
  put_vec3(f, p + "particles/position", q.position);
  put_vec3(f, p + "particles/velocity", q.velocity);
  put_vec3(f, p + "particles/angular_velocity", q.angular_velocity);
  put_vec3(f, p + "particles/force", q.force);
  put_vec3(f, p + "particles/torque", q.torque);
  put_vec3(f, p + "particles/prescribed_velocity", q.prescribed_velocity);
  put_vec3(f, p + "particles/prescribed_angular_velocity", q.prescribed_angular_velocity);
  put_vec3(f, p + "particles/external_force", q.external_force);
  put_vec3(f, p + "particles/external_torque", q.external_torque);
  F64 scalars(q.radius.size() * 3);
  I64 ints(q.radius.size() * 2);
  for (std::size_t k = 0; k < q.radius.size(); ++k) {
    scalars[3 * k] = q.radius[k], scalars[3 * k + 1] = q.mass[k], scalars[3 * k + 2] = q.inertia[k];
    ints[2 * k] = q.material[k], ints[2 * k + 1] = q.fixity[k];
  }
  f.write(p + "particles/radius_mass_inertia", scalars, {u(q.radius.size()), 3});
  f.write(p + "particles/material_fixity", ints, {u(q.radius.size()), 2});
  put_rows<dem::Material>(f, p + "materials", s.materials, 3, [](const dem::Material& m, double* r) {
    r[0] = m.density, r[1] = m.density_scale, r[2] = m.local_damping;
  });
  put_rows<dem::LinearContactParams>(f, p + "contact_table", s.contact_table, 7,
                                     [](const dem::LinearContactParams& l, double* r) {
                                       r[0] = l.normal_stiffness, r[1] = l.shear_stiffness, r[2] = l.friction,
                                       r[3] = l.normal_damping_ratio, r[4] = l.shear_damping_ratio,
                                       r[5] = l.normal_damping_rate, r[6] = l.shear_damping_rate;
                                     });
  I64 forms(s.contact_table.size() * 2);
  for (std::size_t k = 0; k < s.contact_table.size(); ++k) {
    forms[2 * k] = static_cast<std::int64_t>(s.contact_table[k].damping);
    forms[2 * k + 1] = k < s.contact_table_set.size() ? s.contact_table_set[k] : 0;
  }
  f.write(p + "contact_table_form_set", forms, {u(s.contact_table.size()), 2});
  put_rows<dem::BondParams>(f, p + "bond_params", s.bond_params, 6, [](const dem::BondParams& b, double* r) {
    r[0] = b.normal_stiffness, r[1] = b.shear_stiffness, r[2] = b.normal_strength, r[3] = b.shear_strength,
    r[4] = b.normal_damping_ratio, r[5] = b.shear_damping_ratio;
  });
  put_ints<dem::Bond>(f, p + "bonds/ids", s.bonds, 4, [](const dem::Bond& b, std::int64_t* r) {
    r[0] = b.i, r[1] = b.j, r[2] = b.params, r[3] = b.broken ? 1 : 0;
  });
  put_rows<dem::Bond>(f, p + "bonds/state", s.bonds, 4, [](const dem::Bond& b, double* r) {
    r[0] = b.rest_length, r[1] = b.shear[0], r[2] = b.shear[1], r[3] = b.shear[2];
  });
  put_walls<dem::PlaneWall>(f, p + "plane_walls", s.plane_walls, 13, [](const dem::PlaneWall& w, double* r) {
    for (int d = 0; d < 3; ++d) r[d] = w.point[d], r[3 + d] = w.normal[d], r[6 + d] = w.velocity[d];
    r[9] = w.area;
  });
  put_walls<dem::CylinderWall>(f, p + "cylinder_walls", s.cylinder_walls, 12, [](const dem::CylinderWall& w, double* r) {
    for (int d = 0; d < 3; ++d) r[d] = w.axis_point[d], r[3 + d] = w.axis[d];
    r[6] = w.radius, r[7] = w.radial_velocity, r[8] = w.height;
  });
  put_rows<dem::WallLoad>(f, p + "plane_walls/loads", s.plane_wall_loads, 8, load_row);
  put_rows<dem::WallLoad>(f, p + "cylinder_walls/loads", s.cylinder_wall_loads, 8, load_row);
  put_ints<dem::ContactHistory>(f, p + "contacts/ids", s.contacts, 2, [](const dem::ContactHistory& h, std::int64_t* r) {
    r[0] = h.i, r[1] = h.j;
  });
  put_rows<dem::ContactHistory>(f, p + "contacts/shear", s.contacts, 3, [](const dem::ContactHistory& h, double* r) {
    r[0] = h.shear[0], r[1] = h.shear[1], r[2] = h.shear[2];
  });
  put_ints<dem::WallContactHistory>(f, p + "wall_contacts/ids", s.wall_contacts, 2,
                                    [](const dem::WallContactHistory& h, std::int64_t* r) { r[0] = h.wall, r[1] = h.particle; });
  put_rows<dem::WallContactHistory>(f, p + "wall_contacts/shear", s.wall_contacts, 3,
                                    [](const dem::WallContactHistory& h, double* r) {
                                      r[0] = h.shear[0], r[1] = h.shear[1], r[2] = h.shear[2];
                                    });
  put_vec3(f, p + "neighbour_reference", s.neighbour_reference);
  F64 e(energy_fields);
  energy_row(s.energy, e.data());
  f.write(p + "energy", e);
}

dem::DemState read_dem_state(const H5File& f, const std::string& g) {
  const std::string p = g + "/";
  dem::DemState s;
  std::size_t rows = 0;
  const F64 cv = get_rows(f, p + "config/vectors", 10, rows);
  s.config.gravity = {cv[0], cv[1], cv[2]};
  s.config.radial_axis_point = {cv[3], cv[4], cv[5]};
  s.config.radial_axis = {cv[6], cv[7], cv[8]};
  s.config.skin = cv[9];
  const I64 ci = get_ints(f, p + "config/ints", 2, rows);
  s.config.threads = static_cast<int>(ci[0]);
  s.config.track_energy = ci[1] != 0;
  if (f.exists(p + "config/implicit_dashpots"))  // absent in state files before the key
    s.config.implicit_dashpots = get_ints(f, p + "config/implicit_dashpots", 1, rows)[0] != 0;
  const F64 clock = get_rows(f, p + "clock", 2, rows);
  s.time = clock[0], s.skin = clock[1];
  const I64 counters = get_ints(f, p + "counters", 3, rows);
  s.step = counters[0], s.forces_current = counters[1] != 0;
  s.contact_table_size = static_cast<int>(counters[2]);
  std::size_t n = 0;
  const F64 rmi = get_rows(f, p + "particles/radius_mass_inertia", 3, n);
  const I64 mf = get_ints(f, p + "particles/material_fixity", 2, rows);
  if (rows != n) throw Error(f.path() + ": particle arrays disagree in length");
  dem::Particles& q = s.particles;
  q.position = get_vec3(f, p + "particles/position", n);
  q.velocity = get_vec3(f, p + "particles/velocity", n);
  q.angular_velocity = get_vec3(f, p + "particles/angular_velocity", n);
  q.force = get_vec3(f, p + "particles/force", n);
  q.torque = get_vec3(f, p + "particles/torque", n);
  q.prescribed_velocity = get_vec3(f, p + "particles/prescribed_velocity", n);
  q.prescribed_angular_velocity = get_vec3(f, p + "particles/prescribed_angular_velocity", n);
  q.external_force = get_vec3(f, p + "particles/external_force", n);
  q.external_torque = get_vec3(f, p + "particles/external_torque", n);
  q.radius.resize(n), q.mass.resize(n), q.inertia.resize(n), q.material.resize(n), q.fixity.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    q.radius[k] = rmi[3 * k], q.mass[k] = rmi[3 * k + 1], q.inertia[k] = rmi[3 * k + 2];
    q.material[k] = static_cast<int>(mf[2 * k]), q.fixity[k] = static_cast<std::uint8_t>(mf[2 * k + 1]);
  }
  const F64 mats = get_rows(f, p + "materials", 3, rows);
  for (std::size_t k = 0; k < rows; ++k) s.materials.push_back({mats[3 * k], mats[3 * k + 1], mats[3 * k + 2]});
  for_each_item(f, p + "contact_table", 7, p + "contact_table_form_set", 2, [&](const double* r, const std::int64_t* i) {
    dem::LinearContactParams l;
    l.normal_stiffness = r[0], l.shear_stiffness = r[1], l.friction = r[2], l.normal_damping_ratio = r[3];
    l.shear_damping_ratio = r[4], l.normal_damping_rate = r[5], l.shear_damping_rate = r[6];
    l.damping = static_cast<dem::DampingForm>(i[0]);
    s.contact_table.push_back(l);
    s.contact_table_set.push_back(static_cast<unsigned char>(i[1]));
  });
  const F64 bp = get_rows(f, p + "bond_params", 6, rows);
  for (std::size_t k = 0; k < rows; ++k) {
    dem::BondParams b;
    const double* r = bp.data() + 6 * k;
    b.normal_stiffness = r[0], b.shear_stiffness = r[1], b.normal_strength = r[2], b.shear_strength = r[3];
    b.normal_damping_ratio = r[4], b.shear_damping_ratio = r[5];
    s.bond_params.push_back(b);
  }
  for_each_item(f, p + "bonds/state", 4, p + "bonds/ids", 4, [&](const double* r, const std::int64_t* i) {
    dem::Bond b;
    b.i = static_cast<int>(i[0]), b.j = static_cast<int>(i[1]), b.params = static_cast<int>(i[2]), b.broken = i[3] != 0;
    b.rest_length = r[0], b.shear = {r[1], r[2], r[3]};
    s.bonds.push_back(b);
  });
  s.plane_walls = get_walls<dem::PlaneWall>(f, p + "plane_walls", 13, [](const double* r, dem::PlaneWall& w) {
    w.point = {r[0], r[1], r[2]}, w.normal = {r[3], r[4], r[5]}, w.velocity = {r[6], r[7], r[8]};
    w.area = r[9];
  });
  s.cylinder_walls = get_walls<dem::CylinderWall>(f, p + "cylinder_walls", 12, [](const double* r, dem::CylinderWall& w) {
    w.axis_point = {r[0], r[1], r[2]}, w.axis = {r[3], r[4], r[5]};
    w.radius = r[6], w.radial_velocity = r[7], w.height = r[8];
  });
  const F64 pl = get_rows(f, p + "plane_walls/loads", 8, rows);
  for (std::size_t k = 0; k < rows; ++k) s.plane_wall_loads.push_back(load_from(pl.data() + 8 * k));
  const F64 cl = get_rows(f, p + "cylinder_walls/loads", 8, rows);
  for (std::size_t k = 0; k < rows; ++k) s.cylinder_wall_loads.push_back(load_from(cl.data() + 8 * k));
  for_each_item(f, p + "contacts/shear", 3, p + "contacts/ids", 2, [&](const double* r, const std::int64_t* i) {
    s.contacts.push_back({static_cast<int>(i[0]), static_cast<int>(i[1]), Vec3(r[0], r[1], r[2])});
  });
  for_each_item(f, p + "wall_contacts/shear", 3, p + "wall_contacts/ids", 2, [&](const double* r, const std::int64_t* i) {
    s.wall_contacts.push_back({static_cast<int>(i[0]), static_cast<int>(i[1]), Vec3(r[0], r[1], r[2])});
  });
  std::size_t refs = 0;
  get_rows(f, p + "neighbour_reference", 3, refs);
  s.neighbour_reference = get_vec3(f, p + "neighbour_reference", refs);
  const F64 e = get_rows(f, p + "energy", energy_fields, rows);
  dem::EnergyBook& b = s.energy;
  b.kinetic_translation = e[0], b.kinetic_rotation = e[1], b.contact_spring = e[2], b.bond_spring = e[3];
  b.dissipated_viscous = e[4], b.dissipated_friction = e[5], b.dissipated_local = e[6];
  b.work_gravity = e[7], b.work_external = e[8], b.work_walls = e[9];
  return s;
}

void write_dem_checkpoint(const std::filesystem::path& path, const dem::DemState& state) {
  write_h5_atomically(path, [&](H5File& f) { write_dem_state(f, "dem", state); });
}

dem::DemState read_dem_checkpoint(const std::filesystem::path& path) {
  const H5File f = H5File::open_read(path.string());
  return read_dem_state(f, "dem");
}

}  // namespace flexmem::io
