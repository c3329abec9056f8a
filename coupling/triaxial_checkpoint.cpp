#include "coupling/triaxial_checkpoint.hpp"

#include <string>

#include "coupling/atomic_file.hpp"
#include "coupling/hdf5_file.hpp"
#include "meshes/error.hpp"

namespace flexmem::coupling {

namespace {

// Tables of doubles, one row per item (integers are exact in a double up to 2^53).
// TODO(checkpoint_io): use the DEM agent's coupling/checkpoint_io for the DemState part once it exists.
class Rows {
 public:
  explicit Rows(std::size_t columns) : columns_(columns) {}
  Rows& operator<<(double v) {
    data_.push_back(v);
    return *this;
  }
  Rows& operator<<(const Eigen::Vector3d& v) { return *this << v.x() << v.y() << v.z(); }
  void write(H5File& f, const std::string& path) const { f.write(path, data_, {data_.size() / columns_, columns_}); }

 private:
  std::size_t columns_;
  std::vector<double> data_;
};

class Reader {
 public:
  Reader(const H5File& f, const std::string& path, std::size_t columns) : data_(f.read_doubles(path)), columns_(columns) {
    if (data_.size() % columns_ != 0) throw Error(f.path() + ": " + path + " has a bad shape");
  }
  std::size_t rows() const { return data_.size() / columns_; }
  double next() { return data_.at(at_++); }
  int next_int() { return static_cast<int>(next()); }
  Eigen::Vector3d vec() {
    const double x = next(), y = next(), z = next();
    return {x, y, z};
  }

 private:
  std::vector<double> data_;
  std::size_t columns_, at_ = 0;
};

void write_vectors(H5File& f, const std::string& path, const std::vector<Eigen::Vector3d>& v) {
  Rows r(3);
  for (const auto& x : v) r << x;
  r.write(f, path);
}
std::vector<Eigen::Vector3d> read_vectors(const H5File& f, const std::string& path) {
  Reader r(f, path, 3);
  std::vector<Eigen::Vector3d> out(r.rows());
  for (auto& x : out) x = r.vec();
  return out;
}

Rows& operator<<(Rows& r, const dem::Servo& s) { return r << double(s.enabled) << s.target_stress << s.relaxation << s.max_velocity; }
dem::Servo read_servo(Reader& r) {
  dem::Servo s;
  s.enabled = r.next() != 0.0;
  s.target_stress = r.next();
  s.relaxation = r.next();
  s.max_velocity = r.next();
  return s;
}
Rows& operator<<(Rows& r, const dem::WallLoad& l) { return r << l.force << l.normal_force << l.stress << l.stiffness << double(l.contacts); }
dem::WallLoad read_load(Reader& r) {
  dem::WallLoad l;
  l.force = r.vec();
  l.normal_force = r.next();
  l.stress = r.next();
  l.stiffness = r.next();
  l.contacts = r.next_int();
  return l;
}

void write_dem(H5File& f, const std::string& g, const dem::DemState& s) {
  const dem::DemConfig& c = s.config;
  Rows config(12);
  config << c.gravity << c.skin << double(c.threads) << double(c.track_energy) << c.radial_axis_point << c.radial_axis;
  config.write(f, g + "/config");
  Rows scalars(4);
  scalars << s.time << double(s.step) << s.skin << double(s.forces_current);
  scalars.write(f, g + "/scalars");
  const dem::Particles& p = s.particles;
  write_vectors(f, g + "/particles/position", p.position);
  write_vectors(f, g + "/particles/velocity", p.velocity);
  write_vectors(f, g + "/particles/angular_velocity", p.angular_velocity);
  write_vectors(f, g + "/particles/force", p.force);
  write_vectors(f, g + "/particles/torque", p.torque);
  write_vectors(f, g + "/particles/prescribed_velocity", p.prescribed_velocity);
  write_vectors(f, g + "/particles/prescribed_angular_velocity", p.prescribed_angular_velocity);
  write_vectors(f, g + "/particles/external_force", p.external_force);
  write_vectors(f, g + "/particles/external_torque", p.external_torque);
  Rows scalar_fields(5);
  for (int i = 0; i < p.size(); ++i) scalar_fields << p.radius[i] << p.mass[i] << p.inertia[i] << double(p.material[i]) << double(p.fixity[i]);
  scalar_fields.write(f, g + "/particles/scalars");
  Rows materials(3);
  for (const auto& m : s.materials) materials << m.density << m.density_scale << m.local_damping;
  materials.write(f, g + "/materials");
  Rows table(9);
  for (std::size_t k = 0; k < s.contact_table.size(); ++k) {
    const auto& t = s.contact_table[k];
    table << t.normal_stiffness << t.shear_stiffness << t.friction << double(static_cast<int>(t.damping)) << t.normal_damping_ratio
          << t.shear_damping_ratio << t.normal_damping_rate << t.shear_damping_rate << double(s.contact_table_set.at(k));
  }
  table.write(f, g + "/contact_table");
  f.write_attribute(g + "/contact_table", "size", static_cast<std::int64_t>(s.contact_table_size));
  Rows bond_params(6);
  for (const auto& b : s.bond_params)
    bond_params << b.normal_stiffness << b.shear_stiffness << b.normal_strength << b.shear_strength << b.normal_damping_ratio << b.shear_damping_ratio;
  bond_params.write(f, g + "/bond_params");
  Rows bonds(8);
  for (const auto& b : s.bonds) bonds << double(b.i) << double(b.j) << double(b.params) << b.rest_length << b.shear << double(b.broken);
  bonds.write(f, g + "/bonds");
  Rows planes(16);
  for (const auto& w : s.plane_walls) planes << w.point << w.normal << w.velocity << double(w.material) << w.area << w.servo << double(w.enabled);
  planes.write(f, g + "/plane_walls");
  Rows cylinders(15);
  for (const auto& w : s.cylinder_walls)
    cylinders << w.axis_point << w.axis << w.radius << w.radial_velocity << w.height << double(w.material) << w.servo << double(w.enabled);
  cylinders.write(f, g + "/cylinder_walls");
  Rows plane_loads(7), cylinder_loads(7);
  for (const auto& l : s.plane_wall_loads) plane_loads << l;
  for (const auto& l : s.cylinder_wall_loads) cylinder_loads << l;
  plane_loads.write(f, g + "/plane_wall_loads");
  cylinder_loads.write(f, g + "/cylinder_wall_loads");
  Rows contacts(5), wall_contacts(5);
  for (const auto& c : s.contacts) contacts << double(c.i) << double(c.j) << c.shear;
  for (const auto& c : s.wall_contacts) wall_contacts << double(c.wall) << double(c.particle) << c.shear;
  contacts.write(f, g + "/contacts");
  wall_contacts.write(f, g + "/wall_contacts");
  write_vectors(f, g + "/neighbour_reference", s.neighbour_reference);
  const dem::EnergyBook& e = s.energy;
  Rows energy(10);
  energy << e.kinetic_translation << e.kinetic_rotation << e.contact_spring << e.bond_spring << e.dissipated_viscous
         << e.dissipated_friction << e.dissipated_local << e.work_gravity << e.work_external << e.work_walls;
  energy.write(f, g + "/energy");
}

dem::DemState read_dem(const H5File& f, const std::string& g) {
  dem::DemState s;
  {
    Reader r(f, g + "/config", 12);
    s.config.gravity = r.vec();
    s.config.skin = r.next();
    s.config.threads = r.next_int();
    s.config.track_energy = r.next() != 0.0;
    s.config.radial_axis_point = r.vec();
    s.config.radial_axis = r.vec();
  }
  {
    Reader r(f, g + "/scalars", 4);
    s.time = r.next();
    s.step = static_cast<std::int64_t>(r.next());
    s.skin = r.next();
    s.forces_current = r.next() != 0.0;
  }
  dem::Particles& p = s.particles;
  p.position = read_vectors(f, g + "/particles/position");
  p.velocity = read_vectors(f, g + "/particles/velocity");
  p.angular_velocity = read_vectors(f, g + "/particles/angular_velocity");
  p.force = read_vectors(f, g + "/particles/force");
  p.torque = read_vectors(f, g + "/particles/torque");
  p.prescribed_velocity = read_vectors(f, g + "/particles/prescribed_velocity");
  p.prescribed_angular_velocity = read_vectors(f, g + "/particles/prescribed_angular_velocity");
  p.external_force = read_vectors(f, g + "/particles/external_force");
  p.external_torque = read_vectors(f, g + "/particles/external_torque");
  {
    Reader r(f, g + "/particles/scalars", 5);
    for (std::size_t i = 0; i < r.rows(); ++i) {
      p.radius.push_back(r.next());
      p.mass.push_back(r.next());
      p.inertia.push_back(r.next());
      p.material.push_back(r.next_int());
      p.fixity.push_back(static_cast<std::uint8_t>(r.next_int()));
    }
  }
  {
    Reader r(f, g + "/materials", 3);
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::Material m;
      m.density = r.next();
      m.density_scale = r.next();
      m.local_damping = r.next();
      s.materials.push_back(m);
    }
  }
  {
    Reader r(f, g + "/contact_table", 9);
    s.contact_table_size = static_cast<int>(f.read_attribute_int64(g + "/contact_table", "size"));
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::LinearContactParams t;
      t.normal_stiffness = r.next();
      t.shear_stiffness = r.next();
      t.friction = r.next();
      t.damping = static_cast<dem::DampingForm>(r.next_int());
      t.normal_damping_ratio = r.next();
      t.shear_damping_ratio = r.next();
      t.normal_damping_rate = r.next();
      t.shear_damping_rate = r.next();
      s.contact_table.push_back(t);
      s.contact_table_set.push_back(static_cast<unsigned char>(r.next_int()));
    }
  }
  {
    Reader r(f, g + "/bond_params", 6);
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::BondParams b;
      b.normal_stiffness = r.next();
      b.shear_stiffness = r.next();
      b.normal_strength = r.next();
      b.shear_strength = r.next();
      b.normal_damping_ratio = r.next();
      b.shear_damping_ratio = r.next();
      s.bond_params.push_back(b);
    }
  }
  {
    Reader r(f, g + "/bonds", 8);
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::Bond b;
      b.i = r.next_int();
      b.j = r.next_int();
      b.params = r.next_int();
      b.rest_length = r.next();
      b.shear = r.vec();
      b.broken = r.next() != 0.0;
      s.bonds.push_back(b);
    }
  }
  {
    Reader r(f, g + "/plane_walls", 16);
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::PlaneWall w;
      w.point = r.vec();
      w.normal = r.vec();
      w.velocity = r.vec();
      w.material = r.next_int();
      w.area = r.next();
      w.servo = read_servo(r);
      w.enabled = r.next() != 0.0;
      s.plane_walls.push_back(w);
    }
  }
  {
    Reader r(f, g + "/cylinder_walls", 15);
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::CylinderWall w;
      w.axis_point = r.vec();
      w.axis = r.vec();
      w.radius = r.next();
      w.radial_velocity = r.next();
      w.height = r.next();
      w.material = r.next_int();
      w.servo = read_servo(r);
      w.enabled = r.next() != 0.0;
      s.cylinder_walls.push_back(w);
    }
  }
  {
    Reader r(f, g + "/plane_wall_loads", 7);
    for (std::size_t k = 0; k < r.rows(); ++k) s.plane_wall_loads.push_back(read_load(r));
    Reader q(f, g + "/cylinder_wall_loads", 7);
    for (std::size_t k = 0; k < q.rows(); ++k) s.cylinder_wall_loads.push_back(read_load(q));
  }
  {
    Reader r(f, g + "/contacts", 5);
    for (std::size_t k = 0; k < r.rows(); ++k) {
      dem::ContactHistory c;
      c.i = r.next_int();
      c.j = r.next_int();
      c.shear = r.vec();
      s.contacts.push_back(c);
    }
    Reader q(f, g + "/wall_contacts", 5);
    for (std::size_t k = 0; k < q.rows(); ++k) {
      dem::WallContactHistory c;
      c.wall = q.next_int();
      c.particle = q.next_int();
      c.shear = q.vec();
      s.wall_contacts.push_back(c);
    }
  }
  s.neighbour_reference = read_vectors(f, g + "/neighbour_reference");
  {
    Reader r(f, g + "/energy", 10);
    dem::EnergyBook& e = s.energy;
    for (double* x : {&e.kinetic_translation, &e.kinetic_rotation, &e.contact_spring, &e.bond_spring, &e.dissipated_viscous,
                      &e.dissipated_friction, &e.dissipated_local, &e.work_gravity, &e.work_external, &e.work_walls})
      *x = r.next();
  }
  return s;
}

void write_driver(H5File& f, const std::string& g, const TriaxialDriverState& d) {
  Rows r(30);
  r << double(static_cast<int>(d.stage)) << double(d.stage_start) << d.dt << double(d.specimen) << double(d.membrane_first)
    << double(d.membrane_count) << double(d.mat_specimen) << double(d.mat_platen) << double(d.mat_cylinder) << double(d.mat_membrane)
    << double(d.bottom) << double(d.top) << double(d.cylinder) << d.growth_scale << d.membrane_density_scale << d.membrane_radius
    << d.membrane_ball_radius << d.H0 << d.V0 << d.V0_radial << d.next_output << double(d.next_snapshot)
    << d.consolidated_porosity << d.consolidated_coordination << d.specimen_critical_dt;
  for (int k = 0; k < 5; ++k) r << 0.0;  // reserved
  r.write(f, g + "/scalars");
  f.write(g + "/final_radius", d.final_radius);
  std::vector<std::int64_t> band(d.band.begin(), d.band.end());
  f.write(g + "/band", band);
}

TriaxialDriverState read_driver(const H5File& f, const std::string& g) {
  TriaxialDriverState d;
  Reader r(f, g + "/scalars", 30);
  d.stage = static_cast<TriaxialStage>(r.next_int());
  d.stage_start = static_cast<std::int64_t>(r.next());
  d.dt = r.next();
  for (int* x : {&d.specimen, &d.membrane_first, &d.membrane_count, &d.mat_specimen, &d.mat_platen, &d.mat_cylinder,
                 &d.mat_membrane, &d.bottom, &d.top, &d.cylinder})
    *x = r.next_int();
  for (double* x : {&d.growth_scale, &d.membrane_density_scale, &d.membrane_radius, &d.membrane_ball_radius, &d.H0, &d.V0,
                    &d.V0_radial, &d.next_output})
    *x = r.next();
  d.next_snapshot = r.next_int();
  d.consolidated_porosity = r.next();
  d.consolidated_coordination = r.next();
  d.specimen_critical_dt = r.next();
  d.final_radius = f.read_doubles(g + "/final_radius");
  for (std::int64_t b : f.read_int64(g + "/band")) d.band.push_back(static_cast<int>(b));
  return d;
}

}  // namespace

void write_triaxial_checkpoint(const std::filesystem::path& path, const TriaxialCheckpoint& cp) {
  const std::filesystem::path tmp = temporary_path_for(path);
  {
    H5File f = H5File::create(tmp.string());
    f.write_attribute("/", "format", std::string("flexmem triaxial checkpoint 1"));
    write_dem(f, "/dem", cp.dem);
    write_driver(f, "/driver", cp.driver);
    write_record(f, "/record", cp.record);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot write checkpoint '" + path.string() + "': " + ec.message());
}

TriaxialCheckpoint read_triaxial_checkpoint(const std::filesystem::path& path) {
  const H5File f = H5File::open_read(path.string());
  if (f.read_attribute_string("/", "format") != "flexmem triaxial checkpoint 1") {
    throw Error(path.string() + " is not a flexmem triaxial checkpoint (format attribute)");
  }
  TriaxialCheckpoint cp;
  cp.dem = read_dem(f, "/dem");
  cp.driver = read_driver(f, "/driver");
  cp.record = read_record(f, "/record");
  return cp;
}

}  // namespace flexmem::coupling
