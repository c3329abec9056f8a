// Strain-energy equivalence (paper §4): Eq. 25 against the numerical lattice sum (Eq. 16),
// plane-stress elasticity and the bond energy of a periodic hexagonal patch; the ball
// network stiffness against its own kinematics (rigid-body modes, energy).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dem/bond_network_stiffness.hpp"
#include "dem/membrane_stiffness.hpp"
#include "core/error.hpp"
#include "meshes/hex_cylinder.hpp"

using namespace flexmem;

TEST_CASE("Eq. 25 reproduces the paper's Table 2/3 stiffnesses", "[dem][stiffness]") {
  // docs/paper_errata.md: Table 2's 541.266 / 180.422 N/m are Eq. 25 with t = 0.6 mm; t = 0.3 mm gives 270.63 / 90.21.
  CHECK(dem::normal_stiffness(1.25e6, 0.2, 6e-4) == Approx(541.266).epsilon(1e-6));
  CHECK(dem::shear_stiffness(1.25e6, 0.2, 6e-4) == Approx(180.422).epsilon(1e-6));
  CHECK(dem::normal_stiffness(1.25e6, 0.2, 3e-4) == Approx(270.633).epsilon(1e-5));
  CHECK(dem::shear_stiffness(1.25e6, 0.2, 3e-4) == Approx(90.211).epsilon(1e-5));
  CHECK(dem::shear_stiffness(1.0e6, 1.0 / 3.0, 1e-3) == Approx(0.0).margin(1e-9));
}

TEST_CASE("Numerical lattice sum of Eq. 16 equals plane-stress elasticity for -1 < nu <= 1/3", "[dem][stiffness]") {
  for (double nu : {-0.9, -0.5, 0.0, 0.1, 0.2, 0.3, 1.0 / 3.0}) {
    for (double orientation : {0.0, 0.3, 1.0}) {
      for (double L : {2e-4, 2e-3, 0.05}) {
        const double E = 1.25e6, t = 3e-4;
        const Eigen::Matrix3d lattice = dem::lattice_elasticity(dem::normal_stiffness(E, nu, t),
                                                                dem::shear_stiffness(E, nu, t), t, L, orientation);
        // Independent: the plane-stress matrix written out here (Eq. 22 with its (2,2) entry corrected, docs/paper_errata.md).
        const double f = E / (1 - nu * nu);
        Eigen::Matrix3d C;
        C << f, f * nu, 0, f * nu, f, 0, 0, 0, f * (1 - nu) / 2;
        INFO("nu " << nu << " orientation " << orientation << " L " << L);
        CHECK((lattice - C).cwiseAbs().maxCoeff() <= 1e-12 * f);
      }
    }
  }
}

TEST_CASE("The pair-bond ball model rejects nu > 1/3 and points to the area term and the FEM model", "[dem][stiffness]") {
  REQUIRE_THROWS_AS(dem::shear_stiffness(1e6, 0.4, 1e-3), Error);
  REQUIRE_THROWS_WITH(dem::normal_stiffness(1e6, 0.49, 1e-3),
                      Catch::Contains("1/3") && Catch::Contains("area term") && Catch::Contains("fem model"));
  REQUIRE_THROWS_WITH(dem::normal_stiffness(-1e6, 0.2, 1e-3), Catch::Contains("youngs"));
  REQUIRE_THROWS_WITH(dem::normal_stiffness(1e6, 0.2, 0.0), Catch::Contains("thickness"));
  REQUIRE_THROWS_AS(dem::normal_stiffness(1e6, -1.0, 1e-3), Error);
}

TEST_CASE("Bond energy of a periodic hexagonal patch equals the continuum energy (Eq. 3 vs 1/2 eps:C:eps)",
          "[dem][stiffness]") {
  const double E = 2.0e6, nu = 0.25, t = 5e-4, L = 1e-3;
  const double kn = dem::normal_stiffness(E, nu, t), ks = dem::shear_stiffness(E, nu, t);
  const int cells = 7;  // a 7 x 7 periodic patch: 49 nodes, 3 bonds per node (each bond once)
  const double f = E / (1 - nu * nu);
  Eigen::Matrix3d C;
  C << f, f * nu, 0, f * nu, f, 0, 0, 0, f * (1 - nu) / 2;
  for (const Eigen::Vector3d& strain : {Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(0, -2e-3, 0),
                                        Eigen::Vector3d(0, 0, 3e-3), Eigen::Vector3d(1e-3, -4e-4, 2.5e-3)}) {
    double bonds = 0.0;
    for (int node = 0; node < cells * cells; ++node)
      for (int d = 0; d < 3; ++d)
        bonds += dem::bond_energy_uniform_strain(kn, ks, L * Eigen::Vector2d(std::cos(d * M_PI / 3), std::sin(d * M_PI / 3)),
                                                 strain);
    const double area = cells * cells * std::sqrt(3.0) / 2.0 * L * L;  // one rhombic cell per node
    CHECK(bonds == Approx(0.5 * strain.dot(C * strain) * area * t).epsilon(1e-12));
  }
}

namespace {
std::vector<Eigen::Vector3d> to_vec(const Eigen::VectorXd& q, int offset) {
  std::vector<Eigen::Vector3d> out(q.size() / 6);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = q.segment<3>(6 * i + offset);
  return out;
}
}  // namespace

TEST_CASE("Ball network stiffness: rigid-body modes are free, energy matches the bond kinematics", "[dem][network]") {
  meshes::CylinderSpec spec;
  spec.radius = 0.01;
  spec.height = 0.01;
  spec.ratio = 4.0;  // 13 balls per ring
  const meshes::HexCylinder hex = meshes::make_hex_cylinder(spec);
  const auto& mesh = hex.mesh;
  const int n = static_cast<int>(mesh.nodes.size());
  dem::BondNetworkParameters p{dem::normal_stiffness(1e6, 0.2, 1e-3), dem::shear_stiffness(1e6, 0.2, 1e-3), 0.5};
  const std::vector<Eigen::Matrix3d> frames(n, Eigen::Matrix3d::Identity());
  const Eigen::SparseMatrix<double> K = dem::bond_network_stiffness(mesh, p, frames);
  REQUIRE(K.rows() == 6 * n);
  CHECK((Eigen::MatrixXd(K) - Eigen::MatrixXd(K).transpose()).cwiseAbs().maxCoeff() < 1e-12 * p.normal_stiffness);
  // Rigid motion u = U + W x x, w = W: every bond's contact-point displacement vanishes.
  const Eigen::Vector3d U(1e-4, -2e-4, 3e-4), W(0.3, -0.2, 0.5);
  Eigen::VectorXd q(6 * n);
  for (int i = 0; i < n; ++i) {
    q.segment<3>(6 * i) = U + W.cross(mesh.nodes[i]);
    q.segment<3>(6 * i + 3) = W;
  }
  CHECK((K * q).norm() < 1e-12 * p.normal_stiffness * q.norm());
  // Random state: 1/2 q^T K q equals the energy summed bond by bond (Eq. 3).
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1e-4);
  for (int k = 0; k < q.size(); ++k) q(k) = g(rng) * (k % 6 < 3 ? 1.0 : 100.0);
  const double e = dem::bond_network_energy(mesh, p, to_vec(q, 0), to_vec(q, 3));
  CHECK(0.5 * q.dot(K * q) == Approx(e).epsilon(1e-12));
  // A node frame only re-expresses the dofs: same energy.
  std::vector<Eigen::Matrix3d> rotated(n, Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix());
  const Eigen::SparseMatrix<double> Kr = dem::bond_network_stiffness(mesh, p, rotated);
  Eigen::VectorXd qr(6 * n);
  for (int i = 0; i < n; ++i) {
    qr.segment<3>(6 * i) = rotated[i].transpose() * q.segment<3>(6 * i);
    qr.segment<3>(6 * i + 3) = rotated[i].transpose() * q.segment<3>(6 * i + 3);
  }
  CHECK(0.5 * qr.dot(Kr * qr) == Approx(e).epsilon(1e-12));
  REQUIRE_THROWS_AS(dem::bond_network_stiffness(mesh, {p.normal_stiffness, -1.0, 1.0}, frames), Error);
}
