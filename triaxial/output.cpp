#include "triaxial/output.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "core/error.hpp"
#include "triaxial/case.hpp"
#include "triaxial/strains.hpp"

namespace flexmem::triaxial {

namespace {

std::vector<double> flatten(const std::vector<Eigen::Vector3d>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

std::vector<Eigen::Vector3d> unflatten(const std::vector<double>& v) {
  std::vector<Eigen::Vector3d> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

template <std::size_t N>
std::vector<std::int64_t> flatten_ints(const std::vector<std::array<int, N>>& v) {
  std::vector<std::int64_t> out;
  out.reserve(N * v.size());
  for (const auto& a : v)
    for (int x : a) out.push_back(x);
  return out;
}

template <std::size_t N>
std::vector<std::array<int, N>> unflatten_ints(const std::vector<std::int64_t>& v) {
  std::vector<std::array<int, N>> out(v.size() / N);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t k = 0; k < N; ++k) out[i][k] = static_cast<int>(v[N * i + k]);
  return out;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

std::string snapshot_group(const std::string& group, std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "%04zu", k);
  return group + "/snapshots/" + name;
}

// Optional datasets: written only when non-empty, read back empty when absent (files of older versions).
void write_vectors(io::H5File& f, const std::string& path, const std::vector<Eigen::Vector3d>& v) {
  if (!v.empty()) f.write(path, flatten(v), {v.size(), 3});
}
void write_scalars(io::H5File& f, const std::string& path, const std::vector<double>& v) {
  if (!v.empty()) f.write(path, v);
}
std::vector<Eigen::Vector3d> read_vectors(const io::H5File& f, const std::string& path) {
  return f.exists(path) ? unflatten(f.read_doubles(path)) : std::vector<Eigen::Vector3d>{};
}
std::vector<double> read_scalars(const io::H5File& f, const std::string& path) {
  return f.exists(path) ? f.read_doubles(path) : std::vector<double>{};
}

// Per-triangle membrane fields by dataset name, in file order.
std::vector<std::pair<const char*, std::vector<double> MembraneFields::*>> triangle_fields() {
  return {{"strain_major", &MembraneFields::strain_major},   {"strain_minor", &MembraneFields::strain_minor},
          {"strain_hoop", &MembraneFields::strain_hoop},     {"strain_axial", &MembraneFields::strain_axial},
          {"tension_major", &MembraneFields::tension_major}, {"tension_minor", &MembraneFields::tension_minor},
          {"tension_hoop", &MembraneFields::tension_hoop},   {"tension_axial", &MembraneFields::tension_axial}};
}

void write_fields(io::H5File& f, const std::string& sg, const Snapshot& s) {
  const ParticleFields& p = s.particles;
  write_vectors(f, sg + "/particles/displacement_shear", p.displacement_shear);
  if (!p.contact_count.empty()) f.write(sg + "/particles/contact_count", p.contact_count);
  write_scalars(f, sg + "/particles/mean_stress", p.mean_stress);
  const MembraneFields& m = s.membrane;
  write_vectors(f, sg + "/membrane/displacement_install", m.displacement_install);
  write_vectors(f, sg + "/membrane/displacement_shear", m.displacement_shear);
  write_scalars(f, sg + "/membrane/contact_pressure", m.contact_pressure);
  write_vectors(f, sg + "/membrane/contact_force", m.contact_force);
  for (const auto& [name, field] : triangle_fields()) write_scalars(f, sg + "/membrane/" + name, m.*field);
}

void read_fields(const io::H5File& f, const std::string& sg, Snapshot& s) {
  ParticleFields& p = s.particles;
  p.displacement_shear = read_vectors(f, sg + "/particles/displacement_shear");
  if (f.exists(sg + "/particles/contact_count")) p.contact_count = f.read_int64(sg + "/particles/contact_count");
  p.mean_stress = read_scalars(f, sg + "/particles/mean_stress");
  MembraneFields& m = s.membrane;
  m.displacement_install = read_vectors(f, sg + "/membrane/displacement_install");
  m.displacement_shear = read_vectors(f, sg + "/membrane/displacement_shear");
  m.contact_pressure = read_scalars(f, sg + "/membrane/contact_pressure");
  m.contact_force = read_vectors(f, sg + "/membrane/contact_force");
  for (const auto& [name, field] : triangle_fields()) m.*field = read_scalars(f, sg + "/membrane/" + name);
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

const char* stage_name(TriaxialStage s) {
  switch (s) {
    case TriaxialStage::generate: return "generate";
    case TriaxialStage::consolidate: return "consolidate";
    case TriaxialStage::install: return "install";
    case TriaxialStage::release: return "release";
    case TriaxialStage::shear: return "shear";
    case TriaxialStage::done: return "done";
    case TriaxialStage::consolidated: return "consolidated";
  }
  return "unknown";
}

const std::vector<std::string>& history_columns() {
  static const std::vector<std::string> columns = {
      "stage", "step", "time_s", "axial_strain", "volumetric_strain", "volumetric_strain_radial",
      "sigma1_Pa", "sigma3_applied_Pa", "sigma3_measured_Pa", "q_Pa", "p_Pa",
      "volume_divergence_m3", "volume_radial_m3", "height_m", "cross_section_m2",
      "porosity", "coordination", "coordination_mechanical",
      "fabric_1", "fabric_2", "fabric_3", "fabric_zz", "anisotropy_a",
      "unbalanced_ratio", "inertial_number", "barrelling",
      "top_force_N", "bottom_force_N", "kinetic_energy_J",
      "wall_stress_top_Pa", "wall_stress_bottom_Pa", "wall_stress_lateral_Pa",
      "volume_voronoi_m3", "volumetric_strain_voronoi", "core_porosity_voronoi",
      "area_lab_m2", "sigma1_mean_section_Pa", "q_measured_Pa", "membrane_unbalanced_ratio",
      "membrane_axial_force_upper_N", "membrane_axial_force_lower_N", "q_mid_height_Pa"};
  return columns;
}

double mid_height_deviator(const HistoryRow& r) {
  // The axial force the specimen carries at mid-height, from the balance of each half, averaged.
  const double mid_height = 0.5 * (r.top_force - r.membrane_axial_force_upper + r.bottom_force + r.membrane_axial_force_lower);
  return triaxial::deviator_stress(mid_height / r.area_lab, r.sigma3_applied);
}

std::vector<double> HistoryRow::values() const {
  return {static_cast<double>(stage), step, time, axial_strain, volumetric_strain, volumetric_strain_radial,
          sigma1, sigma3_applied, sigma3_measured, q, p,
          volume_divergence, volume_radial, height, cross_section,
          porosity, coordination, coordination_mechanical,
          fabric_1, fabric_2, fabric_3, fabric_zz, anisotropy,
          unbalanced_ratio, inertial_number, barrelling,
          top_force, bottom_force, kinetic_energy,
          wall_stress_top, wall_stress_bottom, wall_stress_lateral,
          volume_voronoi, volumetric_strain_voronoi, core_porosity_voronoi,
          area_lab, sigma1_mean_section, q_measured, membrane_unbalanced_ratio,
          membrane_axial_force_upper, membrane_axial_force_lower, q_mid_height};
}

namespace {
HistoryRow row_from_values(const std::vector<double>& v) {
  HistoryRow r;
  std::size_t k = 0;
  r.stage = static_cast<TriaxialStage>(static_cast<int>(v[k++]));
  for (double* f : {&r.step, &r.time, &r.axial_strain, &r.volumetric_strain, &r.volumetric_strain_radial,
                    &r.sigma1, &r.sigma3_applied, &r.sigma3_measured, &r.q, &r.p,
                    &r.volume_divergence, &r.volume_radial, &r.height, &r.cross_section,
                    &r.porosity, &r.coordination, &r.coordination_mechanical,
                    &r.fabric_1, &r.fabric_2, &r.fabric_3, &r.fabric_zz, &r.anisotropy,
                    &r.unbalanced_ratio, &r.inertial_number, &r.barrelling,
                    &r.top_force, &r.bottom_force, &r.kinetic_energy,
                    &r.wall_stress_top, &r.wall_stress_bottom, &r.wall_stress_lateral,
                    &r.volume_voronoi, &r.volumetric_strain_voronoi, &r.core_porosity_voronoi,
                    &r.area_lab, &r.sigma1_mean_section, &r.q_measured, &r.membrane_unbalanced_ratio,
                    &r.membrane_axial_force_upper, &r.membrane_axial_force_lower, &r.q_mid_height})
    *f = v[k++];
  return r;
}
}  // namespace

std::string history_csv_line(const HistoryRow& row) {
  const std::vector<double> v = row.values();
  std::string line = stage_name(row.stage);
  for (std::size_t k = 1; k < v.size(); ++k) line += "," + number(v[k]);
  return line + "\n";
}

namespace {
// `path` holding the header and `rows`. Rows after a checkpoint's are dropped: the resumed run computes them again.
const std::filesystem::path& rewritten(const std::filesystem::path& path, const std::vector<HistoryRow>& rows) {
  std::string text = join(history_columns(), ",") + "\n";
  for (const HistoryRow& r : rows) text += history_csv_line(r);
  io::write_file_atomically(path, text);
  return path;
}
}  // namespace

HistoryCsv::HistoryCsv(const std::filesystem::path& path, const std::vector<HistoryRow>& rows) : file_(rewritten(path, rows)) {}

void HistoryCsv::append(const HistoryRow& row) { file_.append(history_csv_line(row)); }

void write_record(io::H5File& f, const std::string& group, const TriaxialRecord& rec) {
  const std::string g = group.empty() ? "" : group;
  const std::string root = g.empty() ? "/" : g;
  f.write_attribute(root, "name", rec.name);
  f.write_attribute(root, "membrane_ball_radius", rec.membrane_ball_radius);
  f.write_string(g + "/case", rec.case_toml);
  f.write_string(g + "/notes", join(rec.notes, "\n"));
  std::vector<double> table;
  for (const HistoryRow& r : rec.history) {
    const auto v = r.values();
    table.insert(table.end(), v.begin(), v.end());
  }
  const std::uint64_t cols = history_columns().size();
  f.write(g + "/history/table", table, {rec.history.size(), cols});
  f.write_attribute(g + "/history/table", "columns", join(history_columns(), ","));
  f.write_attribute(g + "/history/table", "stages", std::string("0 generate, 1 consolidate, 2 install, 3 release, 4 shear, 5 done, 6 consolidated"));
  f.write(g + "/membrane/triangles", flatten_ints(rec.membrane_triangles), {rec.membrane_triangles.size(), 3});
  write_vectors(f, g + "/membrane/reference", rec.membrane_reference);
  write_vectors(f, g + "/shear_start/particles", rec.shear_start_particles);
  write_vectors(f, g + "/shear_start/membrane", rec.shear_start_membrane);
  f.write_attribute(g + "/snapshots", "count", static_cast<std::int64_t>(rec.snapshots.size()));
  for (std::size_t k = 0; k < rec.snapshots.size(); ++k) {
    const Snapshot& s = rec.snapshots[k];
    const std::string sg = snapshot_group(g, k);
    f.write_attribute(sg, "axial_strain", s.axial_strain);
    f.write_attribute(sg, "time", s.time);
    f.write_attribute(sg, "step", s.step);
    f.write(sg + "/particles/position", flatten(s.particle_position), {s.particle_position.size(), 3});
    f.write(sg + "/particles/velocity", flatten(s.particle_velocity), {s.particle_velocity.size(), 3});
    f.write(sg + "/particles/radius", s.particle_radius);
    std::vector<std::int64_t> vertex(s.particle_position.size());  // one vertex cell per particle (XDMF topology)
    for (std::size_t i = 0; i < vertex.size(); ++i) vertex[i] = static_cast<std::int64_t>(i);
    f.write(sg + "/particles/vertex", vertex);
    f.write(sg + "/contacts/pairs", flatten_ints(s.contact_pairs), {s.contact_pairs.size(), 2});
    f.write(sg + "/contacts/normal_force", s.contact_normal_force);
    f.write(sg + "/membrane/position", flatten(s.membrane_position), {s.membrane_position.size(), 3});
    f.write(sg + "/pdf/bin_edges", s.pdf_edges);
    f.write(sg + "/pdf/density", s.pdf_density);
    f.write(sg + "/profile/z", s.profile_z);
    f.write(sg + "/profile/radius", s.profile_radius);
    write_fields(f, sg, s);
  }
}

TriaxialRecord read_record(const io::H5File& f, const std::string& group) {
  const std::string g = group.empty() ? "" : group;
  const std::string root = g.empty() ? "/" : g;
  TriaxialRecord rec;
  rec.name = f.read_attribute_string(root, "name");
  rec.membrane_ball_radius = f.read_attribute_double(root, "membrane_ball_radius");
  rec.case_toml = with_keys_of_older_builds(f.read_string(g + "/case"));
  const std::string notes = f.read_string(g + "/notes");
  if (!notes.empty()) rec.notes = split(notes, '\n');
  const std::string columns = f.read_attribute_string(g + "/history/table", "columns");
  const std::vector<std::string>& now = history_columns();
  // The columns before q_mid_height_Pa was added are read too: that column follows from the others.
  const bool without_q_mid = now.back() == "q_mid_height_Pa" && columns == join(std::vector<std::string>(now.begin(), now.end() - 1), ",");
  if (columns != join(now, ",") && !without_q_mid) {
    throw Error(f.path() + ": history columns differ from this flexmem version's; cannot resume");
  }
  const std::vector<double> table = f.read_doubles(g + "/history/table");
  const std::size_t cols = now.size() - (without_q_mid ? 1 : 0);
  for (std::size_t r = 0; r * cols < table.size(); ++r) {
    std::vector<double> v(table.begin() + r * cols, table.begin() + (r + 1) * cols);
    v.resize(now.size(), 0.0);
    HistoryRow row = row_from_values(v);
    if (without_q_mid) row.q_mid_height = mid_height_deviator(row);
    rec.history.push_back(row);
  }
  rec.membrane_triangles = unflatten_ints<3>(f.read_int64(g + "/membrane/triangles"));
  rec.membrane_reference = read_vectors(f, g + "/membrane/reference");
  rec.shear_start_particles = read_vectors(f, g + "/shear_start/particles");
  rec.shear_start_membrane = read_vectors(f, g + "/shear_start/membrane");
  const std::int64_t count = f.read_attribute_int64(g + "/snapshots", "count");
  for (std::int64_t k = 0; k < count; ++k) {
    const std::string sg = snapshot_group(g, static_cast<std::size_t>(k));
    Snapshot s;
    s.axial_strain = f.read_attribute_double(sg, "axial_strain");
    s.time = f.read_attribute_double(sg, "time");
    s.step = f.read_attribute_int64(sg, "step");
    s.particle_position = unflatten(f.read_doubles(sg + "/particles/position"));
    s.particle_velocity = unflatten(f.read_doubles(sg + "/particles/velocity"));
    s.particle_radius = f.read_doubles(sg + "/particles/radius");
    s.contact_pairs = unflatten_ints<2>(f.read_int64(sg + "/contacts/pairs"));
    s.contact_normal_force = f.read_doubles(sg + "/contacts/normal_force");
    s.membrane_position = unflatten(f.read_doubles(sg + "/membrane/position"));
    s.pdf_edges = f.read_doubles(sg + "/pdf/bin_edges");
    s.pdf_density = f.read_doubles(sg + "/pdf/density");
    s.profile_z = f.read_doubles(sg + "/profile/z");
    s.profile_radius = f.read_doubles(sg + "/profile/radius");
    read_fields(f, sg, s);
    rec.snapshots.push_back(std::move(s));
  }
  return rec;
}

std::string triaxial_xdmf(const TriaxialRecord& rec, const std::string& h5) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  auto item = [&](const std::string& path, std::size_t rows, int cols, const char* type, int precision) {
    x << "      <DataItem Dimensions=\"" << rows;
    if (cols > 1) x << " " << cols;
    x << "\" NumberType=\"" << type << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5 << ":" << path
      << "</DataItem>\n";
  };
  // A field with one value (or vector) per point or cell; absent (empty) fields are left out.
  auto attribute = [&](const std::string& name, const std::string& path, std::size_t count, int cols, const char* center,
                       std::size_t expected, const char* type = "Float") {
    if (count == 0 || count != expected) return;
    x << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << (cols == 3 ? "Vector" : "Scalar") << "\" Center=\""
      << center << "\">\n";
    item(path, count, cols, type, 8);
    x << "      </Attribute>\n";
  };
  // Particles: points carrying their radius (ParaView: Point Gaussian with "radius" as scale array, or Glyph).
  x << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < rec.snapshots.size(); ++k) {
    const Snapshot& s = rec.snapshots[k];
    const std::string sg = snapshot_group("", k);
    const std::size_t n = s.particle_position.size();
    x << "    <Grid Name=\"particles_" << k << "\" GridType=\"Uniform\">\n      <Time Value=\"" << s.axial_strain << "\"/>\n";
    // With explicit connectivity ParaView's XDMF reader makes one vertex cell per particle (without, none).
    x << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n";
    item(sg + "/particles/vertex", n, 1, "Int", 8);
    x << "      </Topology>\n";
    x << "      <Geometry GeometryType=\"XYZ\">\n";
    item(sg + "/particles/position", n, 3, "Float", 8);
    x << "      </Geometry>\n";
    attribute("radius", sg + "/particles/radius", n, 1, "Node", n);
    attribute("velocity", sg + "/particles/velocity", n, 3, "Node", n);
    const ParticleFields& p = s.particles;
    attribute("displacement_shear", sg + "/particles/displacement_shear", p.displacement_shear.size(), 3, "Node", n);
    attribute("contact_count", sg + "/particles/contact_count", p.contact_count.size(), 1, "Node", n, "Int");
    attribute("mean_stress", sg + "/particles/mean_stress", p.mean_stress.size(), 1, "Node", n);
    x << "    </Grid>\n";
  }
  x << "  </Grid>\n";
  if (!rec.membrane_triangles.empty()) {
    x << "  <Grid Name=\"membrane\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < rec.snapshots.size(); ++k) {
      const Snapshot& s = rec.snapshots[k];
      const std::string sg = snapshot_group("", k);
      x << "    <Grid Name=\"membrane_" << k << "\" GridType=\"Uniform\">\n      <Time Value=\"" << s.axial_strain << "\"/>\n";
      x << "      <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << rec.membrane_triangles.size() << "\">\n";
      item("/membrane/triangles", rec.membrane_triangles.size(), 3, "Int", 8);
      x << "      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n";
      item(sg + "/membrane/position", s.membrane_position.size(), 3, "Float", 8);
      x << "      </Geometry>\n";
      const MembraneFields& m = s.membrane;
      const std::size_t nodes = s.membrane_position.size(), cells = rec.membrane_triangles.size();
      attribute("displacement_install", sg + "/membrane/displacement_install", m.displacement_install.size(), 3, "Node", nodes);
      attribute("displacement_shear", sg + "/membrane/displacement_shear", m.displacement_shear.size(), 3, "Node", nodes);
      attribute("contact_pressure", sg + "/membrane/contact_pressure", m.contact_pressure.size(), 1, "Node", nodes);
      attribute("contact_force", sg + "/membrane/contact_force", m.contact_force.size(), 3, "Node", nodes);
      for (const auto& [name, field] : triangle_fields())
        attribute(name, sg + "/membrane/" + name, (m.*field).size(), 1, "Cell", cells);
      x << "    </Grid>\n";
    }
    x << "  </Grid>\n";
  }
  x << "</Domain>\n</Xdmf>\n";
  return x.str();
}

void write_triaxial_files(const std::filesystem::path& dir, const TriaxialRecord& record) {
  io::write_h5_atomically(dir / "triaxial.h5", [&](io::H5File& f) { write_record(f, "", record); });
  io::write_file_atomically(dir / "triaxial.xdmf", triaxial_xdmf(record, "triaxial.h5"));
}

}  // namespace flexmem::triaxial
