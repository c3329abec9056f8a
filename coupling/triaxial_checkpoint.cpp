#include "coupling/triaxial_checkpoint.hpp"

#include <string>

#include "coupling/atomic_file.hpp"
#include "coupling/checkpoint_io.hpp"
#include "coupling/hdf5_file.hpp"
#include "meshes/error.hpp"

namespace flexmem::coupling {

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
    f.write_attribute("/", "format", std::string("flexmem triaxial checkpoint 2"));
    write_dem_state(f, "dem", cp.dem);
    write_driver(f, "/driver", cp.driver);
    write_record(f, "/record", cp.record);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot write checkpoint '" + path.string() + "': " + ec.message());
}

TriaxialCheckpoint read_triaxial_checkpoint(const std::filesystem::path& path) {
  const H5File f = H5File::open_read(path.string());
  if (f.read_attribute_string("/", "format") != "flexmem triaxial checkpoint 2") {
    throw Error(path.string() + " is not a flexmem triaxial checkpoint (format attribute)");
  }
  TriaxialCheckpoint cp;
  cp.dem = read_dem_state(f, "dem");
  cp.driver = read_driver(f, "/driver");
  cp.record = read_record(f, "/record");
  return cp;
}

}  // namespace flexmem::coupling
