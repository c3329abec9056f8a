#include "triaxial/checkpoint.hpp"

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>

#include "io/dem_state_file.hpp"
#include "io/hdf5_file.hpp"
#include "core/error.hpp"

namespace flexmem::triaxial {

namespace {

// Tables of doubles, one row per item (integers are exact in a double up to 2^53).
class Rows {
 public:
  explicit Rows(std::size_t columns) : columns_(columns) {}
  Rows& operator<<(double v) {
    data_.push_back(v);
    return *this;
  }
  Rows& operator<<(const Eigen::Vector3d& v) { return *this << v.x() << v.y() << v.z(); }
  void write(io::H5File& f, const std::string& path) const { f.write(path, data_, {data_.size() / columns_, columns_}); }

 private:
  std::size_t columns_;
  std::vector<double> data_;
};

class Reader {
 public:
  Reader(const io::H5File& f, const std::string& path, std::size_t columns) : data_(f.read_doubles(path)), columns_(columns) {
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

void write_driver(io::H5File& f, const std::string& g, const TriaxialDriverState& d) {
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

TriaxialDriverState read_driver(const io::H5File& f, const std::string& g) {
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

void write_vectors(io::H5File& f, const std::string& path, const std::vector<Eigen::Vector3d>& v) {
  Rows r(3);
  for (const auto& x : v) r << x;
  r.write(f, path);
}

std::vector<Eigen::Vector3d> read_vectors(const io::H5File& f, const std::string& path) {
  Reader r(f, path, 3);
  std::vector<Eigen::Vector3d> v(r.rows());
  for (auto& x : v) x = r.vec();
  return v;
}

void write_fem(io::H5File& f, const std::string& g, const FemMembraneCheckpoint& c) {
  write_vectors(f, g + "/reference", c.reference);
  write_vectors(f, g + "/position", c.membrane.position);
  write_vectors(f, g + "/velocity", c.membrane.velocity);
  write_vectors(f, g + "/force", c.membrane.force);
  write_vectors(f, g + "/prescribed_velocity", c.membrane.prescribed_velocity);
  std::vector<std::int64_t> axes;
  for (const auto& a : c.membrane.prescribed)
    for (bool b : a) axes.push_back(b ? 1 : 0);
  f.write(g + "/prescribed", axes, {c.membrane.prescribed.size(), 3});
  write_vectors(f, g + "/bins_built_at", c.contacts.bins_built_at);
  f.write(g + "/history_particle", std::vector<std::int64_t>(c.contacts.history_particle.begin(), c.contacts.history_particle.end()));
  write_vectors(f, g + "/history_point", c.contacts.history_point);
  write_vectors(f, g + "/history_shear", c.contacts.history_shear);
  write_vectors(f, g + "/contact_reactions", c.coupled.contact_reactions);
  write_vectors(f, g + "/pressure_forces", c.pressure_forces);
  f.write_attribute(g, "started", std::int64_t(c.coupled.started ? 1 : 0));
  f.write_attribute(g, "strain_energy", c.coupled.strain_energy);
}

FemMembraneCheckpoint read_fem(const io::H5File& f, const std::string& g) {
  FemMembraneCheckpoint c;
  c.reference = read_vectors(f, g + "/reference");
  c.membrane.position = read_vectors(f, g + "/position");
  c.membrane.velocity = read_vectors(f, g + "/velocity");
  c.membrane.force = read_vectors(f, g + "/force");
  c.membrane.prescribed_velocity = read_vectors(f, g + "/prescribed_velocity");
  const std::vector<std::int64_t> axes = f.read_int64(g + "/prescribed");
  if (axes.size() != 3 * c.membrane.position.size()) throw Error(f.path() + ": " + g + "/prescribed has a bad shape");
  c.membrane.prescribed.resize(c.membrane.position.size());
  for (std::size_t k = 0; k < axes.size(); ++k) c.membrane.prescribed[k / 3][k % 3] = axes[k] != 0;
  c.contacts.bins_built_at = read_vectors(f, g + "/bins_built_at");
  for (std::int64_t i : f.read_int64(g + "/history_particle")) c.contacts.history_particle.push_back(static_cast<int>(i));
  c.contacts.history_point = read_vectors(f, g + "/history_point");
  c.contacts.history_shear = read_vectors(f, g + "/history_shear");
  c.coupled.contact_reactions = read_vectors(f, g + "/contact_reactions");
  c.pressure_forces = read_vectors(f, g + "/pressure_forces");
  c.coupled.started = f.read_attribute_int64(g, "started") != 0;
  c.coupled.strain_energy = f.read_attribute_double(g, "strain_energy");
  return c;
}

// Test hook (tests/apps/test_cli_crash_safety.cpp): FLEXMEM_TEST_KILL_IN_CHECKPOINT=N dies with half of the first checkpoint at step >= N in its temporary.
void kill_if_testing(io::H5File& f, std::int64_t step) {
  const char* at = std::getenv("FLEXMEM_TEST_KILL_IN_CHECKPOINT");
  if (at == nullptr || step < std::atoll(at)) return;
  const std::string part = f.image();
  std::ofstream(f.path(), std::ios::binary).write(part.data(), static_cast<std::streamsize>(part.size() / 2)).flush();
  std::raise(SIGKILL);
}

}  // namespace

void write_triaxial_checkpoint(const std::filesystem::path& path, const TriaxialCheckpoint& cp) {
  io::write_h5_atomically(path, [&](io::H5File& f) {
    f.write_attribute("/", "format", std::string("flexmem triaxial checkpoint 2"));
    io::write_dem_state(f, "dem", cp.dem);
    kill_if_testing(f, cp.dem.step);
    write_driver(f, "/driver", cp.driver);
    write_record(f, "/record", cp.record);
    if (cp.fem) write_fem(f, "/fem", *cp.fem);
  });
}

TriaxialCheckpoint read_triaxial_checkpoint(const std::filesystem::path& path) {
  const io::H5File f = io::H5File::open_read(path.string());
  if (f.read_attribute_string("/", "format") != "flexmem triaxial checkpoint 2") {
    throw Error(path.string() + " is not a flexmem triaxial checkpoint (format attribute)");
  }
  TriaxialCheckpoint cp;
  cp.dem = io::read_dem_state(f, "dem");
  cp.driver = read_driver(f, "/driver");
  cp.record = read_record(f, "/record");
  if (f.exists("/fem")) cp.fem = read_fem(f, "/fem");
  return cp;
}

}  // namespace flexmem::triaxial
