#pragma once
// What a triaxial run writes: history rows (history.csv, flushed row by row, and
// /history in triaxial.h5), snapshots of particles, contacts and membrane with the force
// PDF and membrane profile, and the XDMF sidecar for ParaView.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/append_file.hpp"
#include "io/hdf5_file.hpp"
#include "triaxial/membrane_fields.hpp"
#include "triaxial/particle_fields.hpp"

namespace flexmem::triaxial {

// Stages of the procedure (paper §5.1); the history's `stage` column names them.
// consolidated: the specimen at sigma_3 with its rigid walls, before a boundary is chosen (numbered last
// so older files keep their numbers).
enum class TriaxialStage : int { generate = 0, consolidate = 1, install = 2, release = 3, shear = 4, done = 5, consolidated = 6 };
const char* stage_name(TriaxialStage s);

// One history row. Strains are NaN before shearing (their reference is the start of shear).
struct HistoryRow {
  TriaxialStage stage = TriaxialStage::generate;
  double step = 0, time = 0;
  double axial_strain = 0, volumetric_strain = 0, volumetric_strain_radial = 0;  // Eqs. 30, 31 (28 and 29 volumes)
  double sigma1 = 0, sigma3_applied = 0, sigma3_measured = 0, q = 0, p = 0;       // Pa
  double volume_divergence = 0, volume_radial = 0, height = 0, cross_section = 0;  // m^3, m^3, m, m^2
  double porosity = 0, coordination = 0, coordination_mechanical = 0;
  double fabric_1 = 0, fabric_2 = 0, fabric_3 = 0, fabric_zz = 0, anisotropy = 0;  // Eq. 32, Eq. 42
  double unbalanced_ratio = 0, inertial_number = 0, barrelling = 0;
  double top_force = 0, bottom_force = 0, kinetic_energy = 0;  // N, N, J
  double wall_stress_top = 0, wall_stress_bottom = 0, wall_stress_lateral = 0;  // Pa (servo stages)
  // Radical Voronoi cells (voronoi_volume.hpp): their total, its strain, the core region's porosity.
  double volume_voronoi = 0, volumetric_strain_voronoi = 0, core_porosity_voronoi = 0;  // m^3, -, -
  // The measurement basis shared by every boundary: the lab area sigma1 uses, sigma1 over the mean
  // section V / H beside it, q with the measured sigma3, and the membrane nodes' unbalanced force.
  double area_lab = 0, sigma1_mean_section = 0, q_measured = 0, membrane_unbalanced_ratio = 0;  // m^2, Pa, Pa, -
  // Axial (z) force the membrane's contacts exert on the specimen, summed over the membrane nodes
  // above / below mid-height; NaN without a membrane. The platen forces and these balance the
  // particles: top - bottom platen force = upper + lower.
  double membrane_axial_force_upper = 0, membrane_axial_force_lower = 0;  // N
  // q on the axial force at mid-height, (top - upper + bottom + lower) / 2, over area_lab: the load the
  // specimen itself carries, whatever part of it the lateral boundary delivers through its sides.
  double q_mid_height = 0;  // Pa

  std::vector<double> values() const;  // in column order, stage as its number
};

// q at mid-height from the row's platen forces, the boundary's axial push and area_lab (HistoryRow::q_mid_height).
double mid_height_deviator(const HistoryRow& r);

// Column names with units, in order (the CSV header; also /history attribute "columns").
const std::vector<std::string>& history_columns();

struct Snapshot {
  double axial_strain = 0, time = 0;
  std::int64_t step = 0;
  std::vector<Eigen::Vector3d> particle_position, particle_velocity;
  std::vector<double> particle_radius;
  std::vector<std::array<int, 2>> contact_pairs;  // specimen-specimen contacts
  std::vector<double> contact_normal_force;       // N
  std::vector<Eigen::Vector3d> membrane_position;  // empty for the rigid boundary
  std::vector<double> pdf_edges, pdf_density;      // Fig. 10
  std::vector<double> profile_z, profile_radius;   // barrelling
  // Fields for ParaView; a part is empty where it is not known (before shear, no membrane, older files).
  ParticleFields particles;
  MembraneFields membrane;
};

// Everything the run has produced so far (kept in memory; the HDF5 file is rewritten whole).
struct TriaxialRecord {
  std::string name, case_toml;
  std::vector<HistoryRow> history;
  std::vector<Snapshot> snapshots;
  std::vector<std::array<int, 3>> membrane_triangles;  // indices into Snapshot::membrane_position
  double membrane_ball_radius = 0.0;
  std::vector<Eigen::Vector3d> membrane_reference;  // m, the membrane nodes as installed (stress-free)
  std::vector<Eigen::Vector3d> shear_start_particles, shear_start_membrane;  // m, at the start of shear
  std::vector<std::string> notes;                      // time step report, warnings, summary lines
};

// Appends rows to history.csv, each handed to the kernel at once, so a killed run keeps them.
class HistoryCsv {
 public:
  // Rewrites `path` atomically with the header and `rows`: a resumed run starts from its checkpoint's rows.
  HistoryCsv(const std::filesystem::path& path, const std::vector<HistoryRow>& rows);
  void append(const HistoryRow& row);  // throws flexmem::Error naming the file if the row cannot be written

 private:
  io::AppendFile file_;
};
std::string history_csv_line(const HistoryRow& row);

// Writes triaxial.h5 and triaxial.xdmf in `dir`, each atomically (io/atomic_file.hpp).
void write_triaxial_files(const std::filesystem::path& dir, const TriaxialRecord& record);

// The HDF5 part alone, into an open file under `group` ("" = root); used by checkpoints too.

void write_record(io::H5File& file, const std::string& group, const TriaxialRecord& record);
TriaxialRecord read_record(const io::H5File& file, const std::string& group);

std::string triaxial_xdmf(const TriaxialRecord& record, const std::string& h5_name);

}  // namespace flexmem::triaxial
