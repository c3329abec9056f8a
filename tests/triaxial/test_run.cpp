// The triaxial procedure on a tiny specimen: consolidation reaches sigma_3 on every wall,
// the membrane carries the cell pressure, a resumed run is bitwise the uninterrupted one,
// and bad input stops with a message naming the cause.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "io/hdf5_file.hpp"
#include "triaxial/checkpoint.hpp"
#include "triaxial/reuse_run.hpp"
#include "triaxial/triaxial.hpp"
#include "triaxial/case.hpp"
#include "triaxial/output.hpp"
#include "core/error.hpp"
#include "tests/support/files.hpp"
#include "tests/support/tiny_case.hpp"

using namespace flexmem::triaxial;
using flexmem::io::H5File;

using flexmem::testing::fresh_dir;
using flexmem::testing::quiet;
using flexmem::testing::slurp;
using flexmem::testing::tiny_case;

namespace {

TriaxialRecord read_run(const std::filesystem::path& dir) { return read_record(H5File::open_read((dir / "triaxial.h5").string()), ""); }

bool has_note(const TriaxialRecord& rec, const std::string& text) {
  for (const auto& n : rec.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

const HistoryRow* first_shear_row(TriaxialRecord&&) = delete;  // the row would dangle: keep the record
const HistoryRow* first_shear_row(const TriaxialRecord& rec) {
  for (const HistoryRow& r : rec.history)
    if (r.stage == TriaxialStage::shear) return &r;
  return nullptr;
}

// A run continued from its checkpoints ends where the uninterrupted one did, bitwise.
void check_resumed_run(const std::filesystem::path& parts, const std::filesystem::path& whole, const TriaxialSummary& whole_summary) {
  const TriaxialSummary b = resume_triaxial(parts, quiet(parts));
  REQUIRE(b.finished);
  CHECK(b.steps == whole_summary.steps);
  CHECK(slurp(parts / "history.csv") == slurp(whole / "history.csv"));
  const TriaxialRecord ra = read_run(whole), rb = read_run(parts);
  REQUIRE(rb.snapshots.size() == ra.snapshots.size());
  CHECK(rb.snapshots.back().particle_position == ra.snapshots.back().particle_position);
  CHECK(rb.snapshots.back().membrane_position == ra.snapshots.back().membrane_position);
  // The fields' references (installed membrane, start of shear) come back with the checkpoint.
  CHECK(rb.snapshots.back().particles.displacement_shear == ra.snapshots.back().particles.displacement_shear);
  CHECK(rb.snapshots.back().particles.mean_stress == ra.snapshots.back().particles.mean_stress);
  CHECK(rb.snapshots.back().membrane.strain_hoop == ra.snapshots.back().membrane.strain_hoop);
  CHECK(rb.snapshots.back().membrane.contact_pressure == ra.snapshots.back().membrane.contact_pressure);
  CHECK(rb.snapshots.back().membrane.contact_force == ra.snapshots.back().membrane.contact_force);
}

// Every field of the snapshots is named in triaxial.xdmf, which parses and matches the HDF5 shapes
// (tests/support/xdmf_fields.py); the membrane's contact pressure balances the applied pressure.
void check_fields(const std::filesystem::path& dir, const TriaxialRecord& rec, const TriaxialCase& c) {
  const std::string command = "/usr/bin/python3 " FLEXMEM_SOURCE_DIR "/tests/support/xdmf_fields.py " + (dir / "triaxial.xdmf").string();
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string listed;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) listed += buffer;
  CHECK(pclose(pipe) == 0);
  for (const char* line : {"particles radius Node", "particles velocity Node", "particles displacement_shear Node",
                           "particles contact_count Node", "particles mean_stress Node", "membrane displacement_install Node",
                           "membrane displacement_shear Node", "membrane contact_pressure Node", "membrane contact_force Node", "membrane strain_major Cell",
                           "membrane strain_minor Cell", "membrane strain_hoop Cell", "membrane strain_axial Cell",
                           "membrane tension_major Cell", "membrane tension_minor Cell", "membrane tension_hoop Cell",
                           "membrane tension_axial Cell"})
    CHECK_THAT(listed, Catch::Contains(std::string(line) + "\n"));

  // Start of shear: the membrane in equilibrium between the applied pressure and the specimen, so
  // the area-weighted contact pressure over the middle half of its height is sigma_3 (to the same
  // 25 % as sigma3_measured: the contacts are discrete).
  const Snapshot& s0 = rec.snapshots.front();
  REQUIRE(s0.membrane.contact_pressure.size() == s0.membrane_position.size());
  double lo = 1e9, hi = -1e9;
  for (const auto& x : s0.membrane_position) lo = std::min(lo, x.z()), hi = std::max(hi, x.z());
  std::vector<double> area(s0.membrane_position.size(), 0.0);
  for (const auto& t : rec.membrane_triangles) {
    const auto& x = s0.membrane_position;
    const double a = 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
    for (int k : t) area[k] += a / 3.0;
  }
  double force = 0.0, total = 0.0;
  for (std::size_t k = 0; k < area.size(); ++k) {
    const double z = s0.membrane_position[k].z();
    if (z < lo + 0.25 * (hi - lo) || z > hi - 0.25 * (hi - lo)) continue;
    force += s0.membrane.contact_pressure[k] * area[k];
    total += area[k];
  }
  CHECK(force / total == Approx(c.test.confining_stress).epsilon(0.25));

  // End: every particle has its fields; the specimen is compressed (mean stress > 0 on average).
  const Snapshot& s1 = rec.snapshots.back();
  const std::size_t n = s1.particle_position.size();
  REQUIRE(s1.particles.displacement_shear.size() == n);
  REQUIRE(s1.particles.mean_stress.size() == n);
  double mean = 0.0;
  for (double v : s1.particles.mean_stress) mean += v / n;
  CHECK(mean > 0.0);
}

// The particles in equilibrium: what the platens push beyond each other is what the membrane pushes
// axially (membrane_axial_force.hpp), to the particles' small unbalanced force.
void check_axial_balance(const HistoryRow& r) {
  INFO("top " << r.top_force << " N, bottom " << r.bottom_force << " N, membrane upper " << r.membrane_axial_force_upper
              << " N, lower " << r.membrane_axial_force_lower << " N");
  CHECK(r.top_force - r.bottom_force ==
        Approx(r.membrane_axial_force_upper + r.membrane_axial_force_lower).margin(0.02 * r.top_force));
}

}  // namespace

TEST_CASE("triaxial run: rigid boundary, consolidation reaches sigma_3 on all walls", "[triaxial_run]") {
  const TriaxialCase c = tiny_case("rigid");
  const auto dir = fresh_dir("triaxial-rigid");
  const TriaxialSummary s = run_triaxial(c, quiet(dir));
  REQUIRE(s.finished);
  const TriaxialRecord rec = read_run(dir);
  const HistoryRow* last = nullptr;
  for (const HistoryRow& r : rec.history)
    if (r.stage == TriaxialStage::consolidate) last = &r;
  REQUIRE(last != nullptr);
  const double target = c.test.confining_stress, tol = c.consolidation.stress_tolerance;
  CHECK(std::abs(last->wall_stress_top / target - 1.0) <= tol);
  CHECK(std::abs(last->wall_stress_bottom / target - 1.0) <= tol);
  CHECK(std::abs(last->wall_stress_lateral / target - 1.0) <= tol);
  // Solids over the wall-bounded volume, independently of the driver's porosity column.
  CHECK(last->porosity > 0.3);
  CHECK(last->porosity < 0.6);
  CHECK(s.final_axial_strain >= c.test.final_axial_strain);
  // The rigid wall's servo keeps sigma_3 while shearing, on the mean over the shearing rows within 0.5 %:
  // its integral term supplies the speed the cylinder follows the specimen with (dem/walls.hpp).
  CHECK(rec.history.back().wall_stress_lateral == Approx(target).epsilon(0.15));
  double lateral = 0.0;
  int shearing = 0;
  for (const HistoryRow& r : rec.history)
    if (r.stage == TriaxialStage::shear && r.axial_strain > 0.0) lateral += r.wall_stress_lateral, ++shearing;
  REQUIRE(shearing > 3);
  INFO("mean lateral stress " << lateral / shearing);
  CHECK(lateral / shearing == Approx(target).epsilon(0.005));
  CHECK(rec.history.back().q > 0.0);
  // A frictionless cylinder pushes radially: no axial force on the specimen, q at mid-height is q.
  CHECK(rec.history.back().membrane_axial_force_upper == 0.0);
  CHECK(rec.history.back().q_mid_height == Approx(rec.history.back().q).epsilon(1e-12));
  // Voronoi cells tile the walled cylinder in every row, from the generation on: their total is
  // pi R^2 H (to the 4096-gon's 2e-7), and while shearing the core's cells hold its spheres at a
  // porosity between dense and loose packing.
  for (const HistoryRow& r : rec.history) {
    CHECK(r.volume_voronoi == Approx(r.volume_divergence).epsilon(1e-6));
    if (r.stage != TriaxialStage::shear) continue;
    CHECK(r.core_porosity_voronoi > 0.3);
    CHECK(r.core_porosity_voronoi < 0.7);
  }
  CHECK(first_shear_row(rec)->volumetric_strain_voronoi == 0.0);
  // The rigid wall went through install and release at the shearing friction and starts shearing
  // with the cylinder at sigma_3 (2 %). Its lab area is A0 (V / V0) (H0 / H) with A0 the consolidated
  // cell's cross-section (shared with the membranes): the walled cross-section V / H times A0 / (V0 / H0),
  // where the cylinder's servo moved it by well under 1 % in area in its own install and release.
  bool installed = false;
  for (const HistoryRow& r : rec.history) installed = installed || r.stage == TriaxialStage::release;
  CHECK(installed);
  const HistoryRow* start = first_shear_row(rec);
  CHECK(start->sigma3_measured == Approx(target).epsilon(0.02));
  const double basis = start->area_lab * start->height / start->volume_divergence;
  CHECK(basis == Approx(1.0).epsilon(0.01));
  for (const HistoryRow& r : rec.history)
    if (r.stage == TriaxialStage::shear) CHECK(r.area_lab * r.height / r.volume_divergence == Approx(basis).epsilon(1e-9));
}

TEST_CASE("triaxial run: ball membrane carries the cell pressure, resume is bitwise", "[triaxial_run]") {
  const TriaxialCase c = tiny_case("ball");
  const auto whole = fresh_dir("triaxial-ball-whole");
  const TriaxialSummary a = run_triaxial(c, quiet(whole));
  REQUIRE(a.finished);
  CHECK(a.membrane_balls > 300);

  const TriaxialRecord rec = read_run(whole);
  // Start of shearing: isotropic (release servo) and the membrane's contact forces balance the
  // applied pressure within 2 %: Eq. 27 acts on the contact surface. On the ball centres it would
  // push with p R / (R - r), 1 + r / (R - r) = 1.14 here (R ~ 12 mm, r = 1.5 mm): beyond the tolerance.
  const HistoryRow* start = first_shear_row(rec);
  REQUIRE(start != nullptr);
  CHECK(start->axial_strain == 0.0);
  CHECK(start->sigma1 == Approx(c.test.confining_stress).epsilon(0.1));
  CHECK(start->sigma3_measured == Approx(c.test.confining_stress).epsilon(0.02));
  CHECK(start->volume_radial == Approx(start->volume_divergence).epsilon(1e-9));  // signed Eqs. 28, 29: one closed surface
  check_axial_balance(*start);
  // Voronoi cells closed by the same contact surface tile the volume Eq. 28 integrates.
  CHECK(rec.history.back().volume_voronoi == Approx(rec.history.back().volume_divergence).epsilon(1e-9));
  REQUIRE(rec.snapshots.size() == 2);
  CHECK(rec.snapshots[0].membrane_position.size() == static_cast<std::size_t>(a.membrane_balls));
  // Particles get explicit vertex cells: without connectivity ParaView's XDMF reader shows none.
  CHECK(slurp(whole / "triaxial.xdmf").find("triaxial.h5:/snapshots/0000/particles/vertex") != std::string::npos);
  CHECK(H5File::open_read((whole / "triaxial.h5").string()).shape("/snapshots/0000/particles/vertex")[0] ==
        rec.snapshots[0].particle_position.size());
  check_fields(whole, rec, c);

  // Interrupted twice (in consolidation and in the release stage), then resumed to the end.
  const auto parts = fresh_dir("triaxial-ball-parts");
  CHECK_FALSE(run_triaxial(c, quiet(parts, 4000)).finished);
  CHECK_FALSE(resume_triaxial(parts, quiet(parts, a.steps - 4000 - 3000)).finished);
  check_resumed_run(parts, whole, a);
  // A stage's note says how many of its steps the process that ended it ran (its wall time's share).
  CHECK(has_note(read_run(parts), " in this process), "));
  CHECK_FALSE(has_note(rec, " in this process"));

  // Sheared to 0.6 % and finished, then carried on to 1 % (--reuse with the longer case): the same
  // run as the one that went to 1 % at once, row for row and bit for bit.
  TriaxialCase shorter = c;
  shorter.test.final_axial_strain = 0.006;
  shorter.output.snapshot_strains = {0.0};
  CHECK(extends_case(shorter, c));
  CHECK_FALSE(extends_case(c, shorter));  // a smaller final strain is another case
  TriaxialCase other_snapshots = shorter;
  other_snapshots.output.snapshot_strains = {0.0, 0.004};  // a snapshot the longer case does not take
  CHECK_FALSE(extends_case(other_snapshots, c));
  TriaxialCase other_key = c;
  other_key.test.confining_stress *= 1.1;
  CHECK_FALSE(extends_case(shorter, other_key));
  const auto extended = fresh_dir("triaxial-ball-extended");
  REQUIRE(run_triaxial(shorter, quiet(extended)).finished);
  CHECK_THROWS_WITH(extend_triaxial(extended, other_key, quiet(extended)), Catch::Contains("does not extend the run in"));
  const TriaxialSummary e = run_or_reuse_triaxial(c, quiet(extended));
  REQUIRE(e.finished);
  CHECK_FALSE(e.reused);
  CHECK(e.steps == a.steps);
  CHECK(slurp(extended / "history.csv") == slurp(whole / "history.csv"));
  const TriaxialRecord rx = read_run(extended);
  REQUIRE(rx.snapshots.size() == rec.snapshots.size());
  CHECK(rx.snapshots.back().particle_position == rec.snapshots.back().particle_position);
  CHECK(rx.snapshots.back().membrane_position == rec.snapshots.back().membrane_position);
  CHECK(has_note(rx, "extended from test.final_axial_strain = 0.006 to 0.01"));
  CHECK(run_or_reuse_triaxial(c, quiet(extended)).reused);  // now it is the longer case's run

  // A file of the format before q_mid_height_Pa (one column fewer) is read, the column computed from the others.
  const auto older = fresh_dir("triaxial-ball-older-columns");
  std::filesystem::create_directories(older);
  std::filesystem::copy_file(whole / "triaxial.h5", older / "triaxial.h5");
  {
    H5File f = H5File::open_append((older / "triaxial.h5").string());
    const std::vector<std::uint64_t> shape = f.shape("/history/table");
    const std::vector<double> table = f.read_doubles("/history/table");
    std::string columns = f.read_attribute_string("/history/table", "columns");
    REQUIRE(columns.size() > 16);
    REQUIRE(columns.substr(columns.size() - 16) == ",q_mid_height_Pa");
    columns.resize(columns.size() - 16);
    std::vector<double> fewer;
    for (std::uint64_t r = 0; r < shape[0]; ++r)
      fewer.insert(fewer.end(), table.begin() + r * shape[1], table.begin() + (r + 1) * shape[1] - 1);
    f.write("/history/table", fewer, {shape[0], shape[1] - 1});
    f.write_attribute("/history/table", "columns", columns);
    f.close();
  }
  const TriaxialRecord ro = read_run(older);
  REQUIRE(ro.history.size() == rec.history.size());
  int compared = 0;
  for (std::size_t k = 0; k < ro.history.size(); ++k) {
    const double x = ro.history[k].q_mid_height, y = rec.history[k].q_mid_height;
    CHECK((x == y || (std::isnan(x) && std::isnan(y))));
    compared += !std::isnan(y);
  }
  CHECK(compared >= 5);  // the shearing rows at least
}

TEST_CASE("triaxial run: ball membrane at nu = 0.49 (area term) carries the cell pressure, resume is bitwise", "[triaxial_run]") {
  TriaxialCase c = tiny_case("ball");
  c.membrane.poisson = 0.49;  // latex: the area term is switched on (auto)
  const auto whole = fresh_dir("triaxial-ball49-whole");
  const TriaxialSummary a = run_triaxial(c, quiet(whole));
  REQUIRE(a.finished);
  const TriaxialRecord rec = read_run(whole);
  const HistoryRow* start = first_shear_row(rec);
  REQUIRE(start != nullptr);
  CHECK(start->sigma3_measured == Approx(c.test.confining_stress).epsilon(0.25));
  // Interrupted 3000 steps before the end: the area terms come back from the checkpoint.
  const auto parts = fresh_dir("triaxial-ball49-parts");
  CHECK_FALSE(run_triaxial(c, quiet(parts, a.steps - 3000)).finished);
  check_resumed_run(parts, whole, a);
}

TEST_CASE("triaxial run: FEM membrane carries the cell pressure, resume is bitwise", "[triaxial_run]") {
  TriaxialCase c = tiny_case("fem");
  c.settle.max_steps = 8000;  // its release converges after 6200 steps with implicit dashpots (4900 at the half step)
  const auto whole = fresh_dir("triaxial-fem-whole");
  const TriaxialSummary a = run_triaxial(c, quiet(whole));
  REQUIRE(a.finished);
  const TriaxialRecord rec = read_run(whole);
  const HistoryRow* start = first_shear_row(rec);
  REQUIRE(start != nullptr);
  // Equilibrium at the start of shearing, as for the ball membrane: platens at sigma_3 and the
  // contact reactions on the membrane balance the applied pressure (2 %).
  CHECK(start->sigma1 == Approx(c.test.confining_stress).epsilon(0.1));
  CHECK(start->sigma3_measured == Approx(c.test.confining_stress).epsilon(0.02));
  CHECK(has_note(rec, "release converged"));
  check_axial_balance(*start);
  // The contact surface starts at the wall radius: pi R_wall^2 H bounds the Eq. 28 volume from
  // above once the pressure has pushed the membrane onto the specimen.
  const double R = 0.5 * c.specimen.diameter;
  CHECK(start->volume_divergence < M_PI * R * R * start->height);
  CHECK(start->volume_divergence > 0.9 * M_PI * R * R * start->height);
  REQUIRE(rec.snapshots.size() == 2);
  CHECK(rec.snapshots.back().membrane_position.size() == static_cast<std::size_t>(a.membrane_balls));
  bool warned = false;  // 3 mm elements on 2 mm particles
  for (const auto& n : rec.notes) warned = warned || n.find("larger than the smallest particle radius") != std::string::npos;
  CHECK(warned);
  check_fields(whole, rec, c);

  // Interrupted in the release stage and in shearing, resumed to the end: bitwise the same.
  const auto parts = fresh_dir("triaxial-fem-parts");
  CHECK_FALSE(run_triaxial(c, quiet(parts, a.steps - 2500)).finished);
  CHECK_FALSE(resume_triaxial(parts, quiet(parts, 1500)).finished);
  check_resumed_run(parts, whole, a);
}

TEST_CASE("triaxial run: FEM membrane with plate bending, resume is bitwise", "[triaxial_run]") {
  // The nodal rotations, spins and moments come back with the checkpoint (interrupted in shearing).
  TriaxialCase c = tiny_case("fem");
  c.membrane.bending = true;
  const auto whole = fresh_dir("triaxial-fem-bending-whole");
  const TriaxialSummary a = run_triaxial(c, quiet(whole));
  REQUIRE(a.finished);
  const TriaxialRecord rec = read_run(whole);
  const HistoryRow* start = first_shear_row(rec);
  REQUIRE(start != nullptr);
  // Within 5 %, not 2 %: the plate carries part of the pressure by bending into the clamped bands (-2.1 % here).
  CHECK(start->sigma3_measured == Approx(c.test.confining_stress).epsilon(0.05));
  const auto parts = fresh_dir("triaxial-fem-bending-parts");
  CHECK_FALSE(run_triaxial(c, quiet(parts, a.steps - 1500)).finished);
  check_resumed_run(parts, whole, a);
}

TEST_CASE("triaxial run: a boundary continued from a consolidated checkpoint equals a whole run", "[triaxial_run]") {
  const TriaxialCase c = tiny_case("rigid");
  const auto whole = fresh_dir("triaxial-branch-whole");
  REQUIRE(run_triaxial(c, quiet(whole)).finished);

  TriaxialCase other = c;
  other.test.boundary = "ball";  // the consolidation does not depend on the boundary
  const auto consolidated = fresh_dir("triaxial-branch-consolidated");
  TriaxialOptions o = quiet(consolidated);
  o.stop_when_consolidated = true;
  const TriaxialSummary s = run_triaxial(other, o);
  CHECK_FALSE(s.finished);
  CHECK(s.stage == "consolidated");

  const auto branch = fresh_dir("triaxial-branch-rigid");
  REQUIRE(continue_consolidated(consolidated, c, quiet(branch)).finished);
  const TriaxialRecord ra = read_run(whole);
  const TriaxialRecord rb = read_run(branch);
  REQUIRE(ra.history.size() == rb.history.size());
  CHECK(ra.history.back().q == rb.history.back().q);
  CHECK(ra.history.back().volume_divergence == rb.history.back().volume_divergence);
  CHECK(ra.snapshots.back().particle_position == rb.snapshots.back().particle_position);

  // Plate bending is the FEM membrane's own key, read when it is installed: the same specimen takes it.
  TriaxialCase bent = c;
  bent.membrane.bending = true;
  const auto bent_dir = fresh_dir("triaxial-branch-fem-bending");
  CHECK_FALSE(continue_consolidated(consolidated, boundary_case(bent, "fem"), quiet(bent_dir, 50)).finished);
  CHECK(stored_case(bent_dir).membrane.bending);
  CHECK(stored_case(bent_dir).test.boundary == "fem");

  // So is the ball membrane's self-contact, set when the membrane is installed: the specimen
  // consolidated with the default ("particle") takes the bonds' Eq. 25 stiffness, 375 / (sqrt(3) 0.8) N/m.
  TriaxialCase soft = c;
  soft.membrane.self_contact = "bond";
  REQUIRE(soft.membrane.young_modulus * soft.membrane.thickness == Approx(375.0));
  REQUIRE(soft.membrane.poisson == 0.2);
  const auto soft_dir = fresh_dir("triaxial-branch-ball-bond");
  CHECK_FALSE(continue_consolidated(consolidated, boundary_case(soft, "ball"), quiet(soft_dir, 50)).finished);
  const TriaxialCheckpoint soft_cp = read_triaxial_checkpoint(soft_dir / checkpoint_file_name);
  const int m = soft_cp.driver.cell.mat_membrane;
  CHECK(soft_cp.dem.contact_table.at(m * soft_cp.dem.contact_table_size + m).normal_stiffness == Approx(270.63).epsilon(1e-4));
  CHECK(stored_case(soft_dir).membrane.self_contact == "bond");

  TriaxialCase changed = c;
  changed.specimen.friction = 0.5;  // not the specimen that was consolidated
  CHECK_THROWS_WITH(continue_consolidated(consolidated, changed, quiet(fresh_dir("triaxial-branch-bad"))),
                    Catch::Contains("differs from the one consolidated"));
}

TEST_CASE("triaxial run: every boundary of one consolidated specimen shears on that cell's cross-section", "[triaxial_run]") {
  TriaxialCase c = tiny_case("ball");
  c.test.final_axial_strain = 0.002;
  c.output.strain_interval = 0.001;
  c.output.snapshot_strains = {0.0};
  const auto consolidated = fresh_dir("triaxial-a0-consolidated");
  TriaxialOptions o = quiet(consolidated);
  o.stop_when_consolidated = true;
  REQUIRE(run_triaxial(c, o).stage == "consolidated");
  // The cell by hand: pi R^2 of the rigid cylinder in the consolidated specimen's engine state.
  const TriaxialCheckpoint cp = read_triaxial_checkpoint(consolidated / checkpoint_file_name);
  const double R = cp.dem.cylinder_walls.at(cp.driver.cell.cylinder).radius;
  const double A0 = M_PI * R * R;
  CHECK(std::abs(R / (0.5 * c.specimen.diameter) - 1.0) > 1e-4);  // the servo moved it from the generation radius
  for (const char* boundary : {"rigid", "ball", "fem"}) {
    INFO(boundary);
    TriaxialCase bc = c;
    bc.test.boundary = boundary;
    const auto dir = fresh_dir(std::string("triaxial-a0-") + boundary);
    REQUIRE(continue_consolidated(consolidated, bc, quiet(dir)).finished);
    const TriaxialCheckpoint done = read_triaxial_checkpoint(dir / checkpoint_file_name);
    CHECK(done.driver.cell.consolidated_area == Approx(A0).epsilon(1e-14));
    const TriaxialRecord rec = read_run(dir);
    const HistoryRow* start = first_shear_row(rec);
    REQUIRE(start != nullptr);
    CHECK(start->area_lab == Approx(A0).epsilon(1e-14));  // e_v = e_a = 0 on the first shearing row
    if (std::string(boundary) == "rigid") continue;
    // A membrane's release servo reads sigma_1 on the same area, although the cylinder backed off
    // in the handover (it would have given pi R'^2 > A0).
    const double R_after = done.dem.cylinder_walls.at(done.driver.cell.cylinder).radius;
    CHECK(R_after > R);
    for (const HistoryRow& r : rec.history)
      if (r.stage == TriaxialStage::release) CHECK(r.area_lab == A0);
    for (int k : {done.driver.cell.bottom, done.driver.cell.top}) CHECK(done.dem.plane_walls.at(k).area == A0);
  }
}

TEST_CASE("triaxial run: the run's wall time sums its segments and is kept with the run", "[triaxial_run]") {
  using Clock = std::chrono::steady_clock;
  const TriaxialCase c = tiny_case("rigid");
  const auto dir = fresh_dir("triaxial-wall-time");
  const auto t0 = Clock::now();
  const TriaxialSummary a = run_triaxial(c, quiet(dir, 3000));
  REQUIRE_FALSE(a.finished);
  CHECK(a.run_wall_seconds == a.wall_seconds);  // one segment so far
  const double first = read_triaxial_checkpoint(dir / checkpoint_file_name).driver.wall_seconds;
  CHECK(first > 0.0);
  CHECK(first <= a.run_wall_seconds);  // checkpointed just before the summary
  const TriaxialSummary b = resume_triaxial(dir, quiet(dir));
  const auto t2 = Clock::now();
  REQUIRE(b.finished);
  CHECK(b.run_wall_seconds == Approx(first + b.wall_seconds).epsilon(1e-12));  // the earlier segment counted
  const double total = read_triaxial_checkpoint(dir / checkpoint_file_name).driver.wall_seconds;
  CHECK(total > b.wall_seconds - 1e-3);
  CHECK(total <= std::chrono::duration<double>(t2 - t0).count());  // inside what a stopwatch outside saw
  CHECK(total > first);
  // Read back as a finished run: the same stored total, nothing ran.
  const TriaxialSummary r = run_or_reuse_triaxial(c, quiet(dir));
  CHECK(r.reused);
  CHECK(r.run_wall_seconds == total);
}

TEST_CASE("triaxial run: a resumed or extended run steps at its own thread count, not its checkpoint's", "[triaxial_run]") {
  TriaxialCase c = tiny_case("rigid");
  c.run.threads = 1;
  const auto dir = fresh_dir("triaxial-resume-threads");
  REQUIRE_FALSE(run_triaxial(c, quiet(dir, 3000)).finished);
  REQUIRE(read_triaxial_checkpoint(dir / checkpoint_file_name).dem.config.threads == 1);
  TriaxialOptions o = quiet(dir);
  o.threads = 2;  // --resume DIR --threads 2
  REQUIRE(resume_triaxial(dir, o).finished);
  CHECK(read_triaxial_checkpoint(dir / checkpoint_file_name).dem.config.threads == 2);
  // Carried to a larger strain with the automatic count (--reuse --threads 0).
  TriaxialCase longer = c;
  longer.test.final_axial_strain += 0.002;
  longer.run.threads = 0;
  REQUIRE(run_or_reuse_triaxial(longer, quiet(dir)).finished);
  CHECK(read_triaxial_checkpoint(dir / checkpoint_file_name).dem.config.threads == 0);
}

TEST_CASE("triaxial run: bad input stops with the cause", "[triaxial_run]") {
  TriaxialCase c = tiny_case("rigid");
  c.consolidation.max_steps = 300;  // far too few to reach sigma_3
  try {
    run_triaxial(c, quiet(fresh_dir("triaxial-short")));
    FAIL("no error");
  } catch (const flexmem::Error& e) {
    CHECK_THAT(e.what(), Catch::Contains("did not reach sigma_3") && Catch::Contains("consolidation.max_steps"));
  }
  c = tiny_case("rigid");
  c.run.timestep = 1e-3;  // s, orders above the stable step
  try {
    run_triaxial(c, quiet(fresh_dir("triaxial-dt")));
    FAIL("no error");
  } catch (const flexmem::Error& e) {
    CHECK_THAT(e.what(), Catch::Contains("run.timestep") && Catch::Contains("stable limit"));
  }
  CHECK_THROWS_AS(resume_triaxial(fresh_dir("triaxial-nothing"), quiet(fresh_dir("triaxial-nothing"))), flexmem::Error);
  {  // a checkpoint of format 5 (a membrane's A0 from the backed-off cylinder) is refused naming what changed
    const auto old = fresh_dir("triaxial-format-5");
    std::filesystem::create_directories(old);
    H5File::create((old / "checkpoint.h5").string()).write_attribute("/", "format", std::string("flexmem triaxial checkpoint 5"));
    CHECK_THROWS_WITH(resume_triaxial(old, quiet(old)), Catch::Contains("consolidated cell's cross-section A0") &&
                                                             Catch::Contains("backed off") && Catch::Contains("rerun the case"));
    CHECK_THROWS_WITH(run_or_reuse_triaxial(tiny_case("ball"), quiet(old)), Catch::Contains("format 'flexmem triaxial checkpoint 5'"));
  }
  {  // a checkpoint of the previous format (ball and FEM fields in /driver and /fem) is refused, not misread
    const auto old = fresh_dir("triaxial-old-checkpoint");
    std::filesystem::create_directories(old);
    H5File::create((old / "checkpoint.h5").string()).write_attribute("/", "format", std::string("flexmem triaxial checkpoint 2"));
    CHECK_THROWS_WITH(resume_triaxial(old, quiet(old)), Catch::Contains("format 'flexmem triaxial checkpoint 2'") &&
                                                             Catch::Contains("an earlier flexmem") && Catch::Contains("rerun the case"));
  }
  // nu above the ball lattice's 1/3 is fine for the rigid wall and the FEM membrane: the run starts.
  for (const char* boundary : {"rigid", "fem"}) {
    c = tiny_case(boundary);
    c.membrane.poisson = 0.45;
    CHECK_FALSE(run_triaxial(c, quiet(fresh_dir(std::string("nu-") + boundary), 50)).finished);
  }
}

TEST_CASE("triaxial run: frictionless platens from the installation on shear the specimen the rough platens prepared", "[triaxial_run]") {
  TriaxialCase rough = tiny_case("rigid");
  rough.test.final_axial_strain = 0.004;
  rough.output.snapshot_strains = {0.0};
  TriaxialCase smooth = rough;
  smooth.walls.platen_friction = 0.0;
  smooth.walls.preparation_platen_friction = rough.walls.platen_friction;
  const auto dir_rough = fresh_dir("triaxial-platens-rough"), dir_smooth = fresh_dir("triaxial-platens-smooth");
  REQUIRE(run_triaxial(rough, quiet(dir_rough)).finished);
  REQUIRE(run_triaxial(smooth, quiet(dir_smooth)).finished);
  const TriaxialRecord a = read_run(dir_rough), b = read_run(dir_smooth);
  // Generation and consolidation see the same platens: the same rows, bit for bit.
  std::size_t prepared = 0;
  while (prepared < a.history.size() && a.history[prepared].stage != TriaxialStage::install) ++prepared;
  REQUIRE(prepared > 0);
  REQUIRE(b.history.size() > prepared);
  for (std::size_t k = 0; k < prepared; ++k) {
    CHECK(b.history[k].stage == a.history[k].stage);
    CHECK(b.history[k].porosity == a.history[k].porosity);
    CHECK(b.history[k].top_force == a.history[k].top_force);
  }
  // Frictionless platens hold no end restraint: the rough ones must carry more axial load at the end.
  CHECK(b.history.back().q < a.history.back().q);
  // Neither a friction coefficient nor -1 (= walls.platen_friction): refused, naming the key.
  TriaxialCase bad = rough;
  bad.walls.preparation_platen_friction = -0.5;
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("walls.preparation_platen_friction = -0.5"));
}
