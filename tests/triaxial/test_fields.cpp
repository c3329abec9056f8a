// Snapshot fields against hand-derived values: membrane strains and tension on a uniformly
// expanded cylinder mesh (the ball and the FEM membrane's installed radii), and the Love-Weber
// mean stress of two spheres pressed together; the fields' round trip through triaxial.h5.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/system.hpp"
#include "io/hdf5_file.hpp"
#include "meshes/hex_cylinder.hpp"
#include "triaxial/membrane_fields.hpp"
#include "triaxial/output.hpp"
#include "triaxial/particle_fields.hpp"

using namespace flexmem;
using triaxial::MembraneFields;
using Vec3 = Eigen::Vector3d;

namespace {

// Hex cylinder of radius R (R / r = 20) whose nodes move radially by the factor 1 + e.
struct Expanded {
  meshes::HexCylinder hex;
  std::vector<Vec3> current, shear_start;
};

Expanded expanded_cylinder(double R, double e) {
  meshes::CylinderSpec spec;
  spec.radius = R;
  spec.height = 0.04;
  spec.ball_radius = R / 20.0;
  Expanded x{meshes::make_hex_cylinder(spec), {}, {}};
  for (const Vec3& X : x.hex.mesh.nodes) {
    x.current.emplace_back((1.0 + e) * X.x(), (1.0 + e) * X.y(), X.z());
    x.shear_start.emplace_back((1.0 + 0.5 * e) * X.x(), (1.0 + 0.5 * e) * X.y(), X.z());
  }
  return x;
}

}  // namespace

TEST_CASE("membrane fields: uniform radial expansion gives hoop strain, no axial strain, plane-stress tension", "[fields]") {
  const fem::MembraneMaterial material{1.25e6, 0.3, 3e-4};  // E Pa, nu, t m
  const double e = 0.02;
  // Green-Lagrange in the hoop direction: ((1 + e)^2 - 1) / 2 = 0.0202; axial 0.
  const double hoop = 0.5 * ((1.0 + e) * (1.0 + e) - 1.0);
  // Plane stress, S = E / (1 - nu^2) (E_h + nu E_a) and (E_a + nu E_h), times t:
  // 1.25e6 / 0.91 * 0.0202 * 3e-4 = 8.3242 N/m hoop, 0.3 of it axial = 2.4973 N/m.
  const double c = material.youngs_modulus / (1.0 - material.poisson_ratio * material.poisson_ratio) * material.thickness;
  REQUIRE(c * hoop == Approx(8.3242).epsilon(1e-4));
  // The ball membrane's nodes sit at R_wall + gap r, the FEM mid-surface at R_wall + t / 2: same strain on both.
  for (const double R : {0.0120 + 0.001 * 0.6, 0.0120 + 1.5e-4}) {
    const Expanded x = expanded_cylinder(R, e);
    const std::vector<Vec3> no_forces;
    const MembraneFields f = triaxial::membrane_fields(x.hex.mesh.triangles, x.hex.mesh.nodes, x.shear_start, x.current,
                                                       no_forces, material);
    const std::size_t m = x.hex.mesh.triangles.size();
    REQUIRE(f.strain_hoop.size() == m);
    REQUIRE(f.tension_axial.size() == m);
    CHECK(f.contact_pressure.empty());
    for (std::size_t k = 0; k < m; ++k) {
      // Each triangle's horizontal edge is a chord stretched by exactly 1 + e; its plane leans off
      // the axis by about half the ring's angular step, which puts O(step^2) hoop strain on the axial side.
      CHECK(f.strain_major[k] == Approx(hoop).epsilon(1e-9));
      CHECK(f.strain_hoop[k] == Approx(hoop).epsilon(1e-9));
      CHECK(std::abs(f.strain_axial[k]) < 2e-3 * hoop);
      CHECK(std::abs(f.strain_minor[k]) < 2e-3 * hoop);
      CHECK(f.tension_hoop[k] == Approx(c * (hoop + material.poisson_ratio * f.strain_axial[k])).epsilon(1e-9));
      CHECK(f.tension_hoop[k] == Approx(8.3242).epsilon(2e-3));
      CHECK(f.tension_axial[k] == Approx(0.3 * 8.3242).epsilon(1e-2));
      CHECK(f.tension_major[k] == Approx(f.tension_hoop[k]).epsilon(1e-9));
    }
    // Displacements: since installation e R radially, since the start of shear half of it.
    for (std::size_t k = 0; k < x.current.size(); ++k) {
      const Vec3& X = x.hex.mesh.nodes[k];
      CHECK(f.displacement_install[k].norm() == Approx(e * std::hypot(X.x(), X.y())).epsilon(1e-12));
      CHECK(f.displacement_shear[k].norm() == Approx(0.5 * e * std::hypot(X.x(), X.y())).epsilon(1e-12));
    }
  }
}

TEST_CASE("membrane fields: with the Biot law the tension follows the stretch linearly", "[fields]") {
  // Hoop stretch 1.2, axial 1: Biot strain 0.2 hoop; T = E / (1 - nu^2) 0.2 and S = T / 1.2, so
  // t S = 1.25e6 / 0.91 * 0.2 * 3e-4 / 1.2 = 68.681 N/m (SVK on the same stretch: 412.09 * 0.22 = 90.66 N/m).
  const fem::MembraneMaterial material{1.25e6, 0.3, 3e-4};
  const Expanded x = expanded_cylinder(0.0126, 0.2);
  const MembraneFields f = triaxial::membrane_fields(x.hex.mesh.triangles, x.hex.mesh.nodes, x.shear_start, x.current, {},
                                                     material, fem::MembraneLaw::biot);
  for (std::size_t k = 0; k < f.tension_hoop.size(); ++k) {
    CHECK(f.strain_hoop[k] == Approx(0.22).epsilon(1e-9));  // the strains stay Green-Lagrange
    CHECK(f.tension_hoop[k] == Approx(68.681).epsilon(3e-3));
  }
}

TEST_CASE("membrane fields: contact pressure is the outward node force over the node's area", "[fields]") {
  // A closed cylinder of radius R pressed from inside by p: on a node of the fine mesh the
  // radial force p A_node (A_node: a third of the adjacent triangles) is read back as p, to
  // the chordal cosine of the flat triangles (1 - cos(half the angular step) < 1e-2).
  const double R = 0.012, p = 2e4;
  const Expanded x = expanded_cylinder(R, 0.0);
  const auto& nodes = x.hex.mesh.nodes;
  std::vector<double> area(nodes.size(), 0.0);
  for (const auto& t : x.hex.mesh.triangles) {
    const double a = 0.5 * (nodes[t[1]] - nodes[t[0]]).cross(nodes[t[2]] - nodes[t[0]]).norm();
    for (int k : t) area[k] += a / 3.0;
  }
  std::vector<Vec3> force(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) force[k] = p * area[k] * Vec3(nodes[k].x(), nodes[k].y(), 0.0).normalized();
  const MembraneFields f = triaxial::membrane_fields(x.hex.mesh.triangles, nodes, {}, nodes, force, {1e6, 0.3, 3e-4});
  REQUIRE(f.contact_pressure.size() == nodes.size());
  CHECK(f.displacement_shear.empty());
  for (double v : f.contact_pressure) CHECK(v == Approx(p).epsilon(1e-2));
  for (double v : f.strain_major) CHECK(std::abs(v) < 1e-12);
}

TEST_CASE("particle fields: Love-Weber mean stress and contact count of two pressed spheres", "[fields]") {
  dem::DemSystem sys;
  const int mat = sys.add_material({2500.0, 1.0, 0.0});
  dem::LinearContactParams law;
  law.normal_stiffness = 1e5;  // N/m
  sys.set_contact(mat, mat, law);
  const double r = 1e-3, overlap = 1e-5;  // m
  sys.add_particle({0, 0, 0}, r, mat);
  sys.add_particle({0, 0, 2 * r - overlap}, r, mat);
  sys.add_particle({0.01, 0, 0}, r, mat);  // touches nothing
  sys.compute_forces();
  const auto& P = sys.particles();
  const std::vector<Vec3> start = {Vec3(0, 0, 0), Vec3(0, 0, 2 * r - overlap - 1e-4), Vec3(0.01, 0, 0)};
  const triaxial::ParticleFields f = triaxial::particle_fields(sys.contacts(), P.position, P.radius, 3, start);
  // F = kn overlap = 1 N at r - overlap / 2 from each centre: sigma = F (r - overlap / 2) / (3 V)
  //   = 1 * 0.995e-3 / (4 pi 1e-9) = 79 180 Pa, compression positive.
  CHECK(f.contact_count == std::vector<std::int64_t>{1, 1, 0});
  CHECK(f.mean_stress[0] == Approx(79180.0).epsilon(1e-4));
  CHECK(f.mean_stress[1] == Approx(79180.0).epsilon(1e-4));
  CHECK(f.mean_stress[2] == 0.0);
  CHECK(f.displacement_shear[1].z() == Approx(1e-4));
  // Contacts with an index beyond the specimen (membrane balls) are not counted.
  const triaxial::ParticleFields first = triaxial::particle_fields(sys.contacts(), P.position, P.radius, 1, {});
  CHECK(first.contact_count == std::vector<std::int64_t>{0});
  CHECK(first.displacement_shear.empty());
}

TEST_CASE("snapshot fields: written to and read back from triaxial.h5; files without them still read", "[fields]") {
  triaxial::TriaxialRecord rec;
  rec.name = "fields";
  rec.membrane_triangles = {{0, 1, 2}};
  rec.membrane_reference = {Vec3(0.01, 0, 0), Vec3(0, 0.01, 0), Vec3(0.01, 0, 0.01)};
  rec.shear_start_particles = {Vec3(0, 0, 0), Vec3(0, 0, 0.002)};
  rec.shear_start_membrane = rec.membrane_reference;
  triaxial::Snapshot s;
  s.particle_position = {Vec3(0, 0, 1e-4), Vec3(0, 0, 0.002)};
  s.particle_velocity = {Vec3::Zero(), Vec3::Zero()};
  s.particle_radius = {1e-3, 1e-3};
  s.membrane_position = {Vec3(0.0102, 0, 0), Vec3(0, 0.0102, 0), Vec3(0.0102, 0, 0.01)};
  s.particles = triaxial::particle_fields({}, s.particle_position, s.particle_radius, 2, rec.shear_start_particles);
  s.membrane = triaxial::membrane_fields(rec.membrane_triangles, rec.membrane_reference, rec.shear_start_membrane,
                                         s.membrane_position, std::vector<Vec3>(3, Vec3(1, 0, 0)), {1e6, 0.3, 3e-4});
  rec.snapshots = {s};

  auto round_trip = [](const triaxial::TriaxialRecord& r) {
    io::H5File f = io::H5File::create_in_memory("fields.h5");
    triaxial::write_record(f, "", r);
    return triaxial::read_record(f, "");
  };
  const triaxial::TriaxialRecord back = round_trip(rec);
  CHECK(back.membrane_reference == rec.membrane_reference);
  CHECK(back.shear_start_particles == rec.shear_start_particles);
  const triaxial::Snapshot& b = back.snapshots.at(0);
  CHECK(b.particles.displacement_shear == s.particles.displacement_shear);
  CHECK(b.particles.contact_count == s.particles.contact_count);
  CHECK(b.membrane.contact_pressure == s.membrane.contact_pressure);
  CHECK(b.membrane.strain_hoop == s.membrane.strain_hoop);
  CHECK(b.membrane.tension_minor == s.membrane.tension_minor);
  const std::string xdmf = triaxial::triaxial_xdmf(back, "triaxial.h5");
  CHECK_THAT(xdmf, Catch::Contains("<Attribute Name=\"mean_stress\" AttributeType=\"Scalar\" Center=\"Node\">"));
  CHECK_THAT(xdmf, Catch::Contains("<Attribute Name=\"strain_hoop\" AttributeType=\"Scalar\" Center=\"Cell\">"));
  CHECK_THAT(xdmf, Catch::Contains("<Attribute Name=\"displacement_shear\" AttributeType=\"Vector\" Center=\"Node\">"));

  // A file of the layout before the fields: everything else reads, the XDMF names no field.
  triaxial::TriaxialRecord older = rec;
  older.membrane_reference.clear();
  older.shear_start_particles.clear();
  older.shear_start_membrane.clear();
  older.snapshots[0].particles = {};
  older.snapshots[0].membrane = {};
  const triaxial::TriaxialRecord old_back = round_trip(older);
  CHECK(old_back.snapshots.at(0).particle_position == s.particle_position);
  CHECK(old_back.snapshots.at(0).membrane.strain_hoop.empty());
  CHECK(old_back.membrane_reference.empty());
  const std::string old_xdmf = triaxial::triaxial_xdmf(old_back, "triaxial.h5");
  CHECK_THAT(old_xdmf, Catch::Contains("Name=\"radius\""));
  CHECK_THAT(old_xdmf, !Catch::Contains("mean_stress") && !Catch::Contains("strain_hoop"));
}
