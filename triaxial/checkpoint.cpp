#include "triaxial/checkpoint.hpp"

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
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

// Format 6: the consolidated cell's cross-section (A0 of every boundary) and the run's wall time in
// /driver. Format 5 took a membrane's A0 from the rigid cylinder after it backed off in the handover
// (1.5-2.6 % too large), format 4 had no A0, format 3 no Voronoi reference volume; format 2 kept ball
// and FEM fields in /driver and /fem instead of the boundary's state in /boundary.
constexpr const char* checkpoint_format = "flexmem triaxial checkpoint 6";
constexpr std::size_t driver_scalars = 22;

// What changed since an older format, for the refusal.
std::string changed_since(const std::string& format) {
  if (format == "flexmem triaxial checkpoint 5")
    return "format 6 measures sigma_1 of every boundary on the consolidated cell's cross-section A0 (format 5 took a membrane's A0 "
           "and its release servo area from the rigid cylinder after it had backed off, 1.5-2.6 % larger) and keeps the run's wall time";
  return "an earlier flexmem";
}

void write_driver(io::H5File& f, const std::string& g, const TriaxialDriverState& d) {
  const TriaxialCell& c = d.cell;
  Rows r(driver_scalars);
  r << double(static_cast<int>(d.stage)) << double(d.stage_start) << d.dt << double(c.specimen) << double(c.mat_specimen)
    << double(c.mat_platen) << double(c.mat_cylinder) << double(c.mat_membrane) << double(c.bottom) << double(c.top)
    << double(c.cylinder) << d.growth_scale << d.H0 << d.V0 << d.V0_radial << d.next_output << double(d.next_snapshot)
    << d.consolidated_porosity << d.consolidated_coordination << d.V0_voronoi
    << c.consolidated_area << d.wall_seconds;
  r.write(f, g + "/scalars");
  f.write(g + "/final_radius", d.final_radius);
}

TriaxialDriverState read_driver(const io::H5File& f, const std::string& g) {
  TriaxialDriverState d;
  TriaxialCell& c = d.cell;
  Reader r(f, g + "/scalars", driver_scalars);
  d.stage = static_cast<TriaxialStage>(r.next_int());
  d.stage_start = static_cast<std::int64_t>(r.next());
  d.dt = r.next();
  for (int* x : {&c.specimen, &c.mat_specimen, &c.mat_platen, &c.mat_cylinder, &c.mat_membrane, &c.bottom, &c.top, &c.cylinder})
    *x = r.next_int();
  for (double* x : {&d.growth_scale, &d.H0, &d.V0, &d.V0_radial, &d.next_output}) *x = r.next();
  d.next_snapshot = r.next_int();
  d.consolidated_porosity = r.next();
  d.consolidated_coordination = r.next();
  d.V0_voronoi = r.next();
  c.consolidated_area = r.next();
  d.wall_seconds = r.next();
  d.final_radius = f.read_doubles(g + "/final_radius");
  return d;
}

// One dataset per table (rows x columns) and their names in the group's "tables" attribute.
void write_boundary(io::H5File& f, const std::string& g, const BoundaryState& b) {
  std::string names;
  for (const auto& [name, t] : b.tables()) {
    f.write(g + "/" + name, t.values, {t.values.size() / t.columns, t.columns});
    names += (names.empty() ? "" : ",") + name;
  }
  f.write_attribute(g, "tables", names);
}

BoundaryState read_boundary(const io::H5File& f, const std::string& g) {
  BoundaryState b;
  std::istringstream names(f.read_attribute_string(g, "tables"));
  for (std::string name; std::getline(names, name, ',');) {
    const std::vector<std::uint64_t> shape = f.shape(g + "/" + name);
    b.put(name, BoundaryState::Table{shape.size() == 2 ? static_cast<std::size_t>(shape[1]) : 1, f.read_doubles(g + "/" + name)});
  }
  return b;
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
    f.write_attribute("/", "format", std::string(checkpoint_format));
    io::write_dem_state(f, "dem", cp.dem);
    kill_if_testing(f, cp.dem.step);
    write_driver(f, "/driver", cp.driver);
    write_record(f, "/record", cp.record);
    write_boundary(f, "/boundary", cp.boundary);
  });
}

TriaxialCheckpoint read_triaxial_checkpoint(const std::filesystem::path& path) {
  const io::H5File f = io::H5File::open_read(path.string());
  const std::string format = f.read_attribute_string("/", "format");
  if (format != checkpoint_format) {
    const bool older = format.rfind("flexmem triaxial checkpoint ", 0) == 0;
    throw Error(path.string() + (older ? " is a checkpoint of format '" + format + "' (" + changed_since(format) + "); this version reads '" +
                                             std::string(checkpoint_format) + "': rerun the case, or resume it with that version"
                                       : std::string(" is not a flexmem triaxial checkpoint (format attribute)")));
  }
  TriaxialCheckpoint cp;
  cp.dem = io::read_dem_state(f, "dem");
  cp.driver = read_driver(f, "/driver");
  cp.record = read_record(f, "/record");
  cp.boundary = read_boundary(f, "/boundary");
  return cp;
}

}  // namespace flexmem::triaxial
