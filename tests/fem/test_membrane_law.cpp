// Large-strain laws of the FEM membrane triangle: the Biot law's frame invariance, force
// consistency with its energy, hand-derived uniaxial stress, small-strain agreement with SVK,
// and a strip stretched by 20 % relaxed to the closed forms of both laws.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

#include "core/error.hpp"
#include "fem/explicit_membrane.hpp"
#include "fem/membrane_law.hpp"
#include "fem/membrane_material.hpp"
#include "tests/fem/membrane_triangle_fixture.hpp"
#include "tests/support/flat_meshes.hpp"

using namespace flexmem::fem;
using Eigen::Vector3d;

namespace {

const double kE = flexmem::testing::kMembraneE, kNu = flexmem::testing::kMembraneNu, kT = flexmem::testing::kMembraneT;
const std::array<Vector3d, 3>& kReference = flexmem::testing::kTiltedTriangle;

// A large, general deformation: stretches of 10-30 % with shear.
std::array<Vector3d, 3> stretched() {
  return {kReference[0] + Vector3d(1e-4, -2e-4, 3e-4), kReference[1] + Vector3d(5e-4, 1e-4, -2e-4),
          kReference[2] + Vector3d(-2e-4, 4e-4, 1e-4)};
}

}  // namespace

TEST_CASE("membrane law: names, and a bad name is refused naming it", "[fem][law]") {
  CHECK(membrane_law("svk") == MembraneLaw::svk);
  CHECK(membrane_law("biot") == MembraneLaw::biot);
  CHECK_THROWS_WITH(membrane_law("neo"), Catch::Contains("\"neo\"") && Catch::Contains("biot"));
}

TEST_CASE("membrane laws: a rigid rotation and translation stores no energy and no force", "[fem][law][svk]") {
  const MembraneLaw law = GENERATE(MembraneLaw::svk, MembraneLaw::biot);
  const SvkTriangle element = make_svk_triangle(kReference[0], kReference[1], kReference[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.3, Vector3d(-0.4, 0.2, 0.9).normalized()).toRotationMatrix();
  std::array<Vector3d, 3> x;
  for (int k = 0; k < 3; ++k) x[k] = R * kReference[k] + Vector3d(-0.3, 0.1, 0.2);
  const SvkResponse r = membrane_response(law, element, C, kT, x);
  CHECK(std::abs(r.energy) < 1e-20);
  for (const auto& f : r.force) CHECK(f.norm() < 1e-12);
}

TEST_CASE("biot membrane: the force is minus the energy gradient, at large strain", "[fem][law]") {
  const SvkTriangle element = make_svk_triangle(kReference[0], kReference[1], kReference[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  const auto x = stretched();
  const SvkResponse r = biot_response(element, C, kT, x);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> green(r.green_strain, Eigen::EigenvaluesOnly);
  REQUIRE(green.eigenvalues()[1] > 0.1);  // really large strain
  const double h = 1e-9;
  for (int node = 0; node < 3; ++node) {
    for (int axis = 0; axis < 3; ++axis) {
      auto plus = x, minus = x;
      plus[node][axis] += h;
      minus[node][axis] -= h;
      const double gradient = (biot_response(element, C, kT, plus).energy - biot_response(element, C, kT, minus).energy) / (2 * h);
      CHECK(-r.force[node][axis] == Approx(gradient).epsilon(1e-6).margin(1e-9));
    }
  }
  Vector3d net = Vector3d::Zero(), moment = Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    net += r.force[k];
    moment += x[k].cross(r.force[k]);
  }
  CHECK(net.norm() < 1e-12);
  CHECK(moment.norm() < 1e-14);
}

TEST_CASE("biot membrane: uniaxial stress, in any orientation, is E (lambda - 1) nominal", "[fem][law]") {
  // Stretch lambda along a direction in the triangle's plane and mu = 1 - nu (lambda - 1) across it:
  // then T22 = E / (1 - nu^2) ((mu - 1) + nu (lambda - 1)) = 0 and T11 = E (lambda - 1); S = T / lambda
  // along the stretch, energy A t E (lambda - 1)^2 / 2. Then the whole triangle is rotated.
  const double lambda = 1.25, mu = 1.0 - kNu * (lambda - 1.0);
  const std::array<Vector3d, 3> X = {Vector3d(0, 0, 0), Vector3d(0.003, 0.0005, 0), Vector3d(0.001, 0.0025, 0)};
  const SvkTriangle element = make_svk_triangle(X[0], X[1], X[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  const double angle = 0.7;  // stretch direction in the plane
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d stretch = Q * Eigen::Vector3d(lambda, mu, 1.0).asDiagonal() * Q.transpose();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.9, Vector3d(0.6, -0.3, 0.2).normalized()).toRotationMatrix();
  std::array<Vector3d, 3> x;
  for (int k = 0; k < 3; ++k) x[k] = R * stretch * X[k];
  const SvkResponse r = biot_response(element, C, kT, x);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> S(r.second_stress, Eigen::EigenvaluesOnly);
  CHECK(S.eigenvalues()[1] == Approx(kE * (lambda - 1.0) / lambda).epsilon(1e-10));
  CHECK(std::abs(S.eigenvalues()[0]) < 1e-9 * kE);
  CHECK(r.energy == Approx(element.reference_area * kT * kE * (lambda - 1.0) * (lambda - 1.0) / 2.0).epsilon(1e-10));
  // SVK on the same stretch has S11 = C : Green strain, so both laws are distinct at this size.
  const SvkResponse s = svk_response(element, C, kT, x);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> Ssvk(s.second_stress, Eigen::EigenvaluesOnly);
  CHECK(Ssvk.eigenvalues()[1] > 1.2 * S.eigenvalues()[1]);
}

TEST_CASE("biot membrane: at small strain it is the SVK (linear CST) triangle", "[fem][law]") {
  const SvkTriangle element = make_svk_triangle(kReference[0], kReference[1], kReference[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  std::array<Vector3d, 3> x = {kReference[0] + Vector3d(1e-8, -2e-8, 3e-8), kReference[1] + Vector3d(6e-8, 1e-8, -2e-8),
                               kReference[2] + Vector3d(-3e-8, 7e-8, 1e-8)};
  const SvkResponse b = biot_response(element, C, kT, x), s = svk_response(element, C, kT, x);
  double largest = 0.0;
  for (const auto& f : s.force) largest = std::max(largest, f.norm());
  for (int k = 0; k < 3; ++k) CHECK((b.force[k] - s.force[k]).norm() < 1e-4 * largest);  // differ at O(strain^2)
  CHECK(b.energy == Approx(s.energy).epsilon(1e-4));
}

TEST_CASE("explicit membrane: a strip stretched by 20 % relaxes to each law's uniaxial closed form", "[fem][law]") {
  const double L = 0.02, W = 0.01, nominal = 0.2;  // nominal stress / E
  const double F = nominal * kE * W * kT;           // N
  const int nx = 10, ny = 5;
  const auto mesh = flexmem::testing::flat_rectangle(L, W, nx, ny);
  const bool biot = GENERATE(false, true);
  ExplicitMembraneParams params;
  params.material = {kE, kNu, kT};
  params.law = biot ? MembraneLaw::biot : MembraneLaw::svk;
  params.density = 1000.0;
  params.damping_rate = 6000.0;
  ExplicitMembrane membrane(mesh, params);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) membrane.prescribe_velocity(j * (nx + 1) + i, Vector3d::Zero(), {i == 0, i == 0 && j == 0, true});
  const double dt = 0.5 * membrane.critical_time_step();
  for (int step = 0; step < 12000; ++step) {
    membrane.begin_step(dt);
    for (int j = 0; j <= ny; ++j) {
      const double share = (j == 0 || j == ny) ? 0.5 / ny : 1.0 / ny;
      membrane.external_force()[j * (nx + 1) + nx] += Vector3d(F * share, 0.0, 0.0);
    }
    membrane.compute_forces();
    membrane.end_step(dt);
  }
  // Biot: E (lambda - 1) = F / (W t). SVK: E lambda (lambda^2 - 1) / 2 = F / (W t), solved by Newton.
  double lambda = 1.0 + nominal;
  if (!biot)
    for (int it = 0; it < 50; ++it) lambda -= (0.5 * lambda * (lambda * lambda - 1.0) - nominal) / (1.5 * lambda * lambda - 0.5);
  const double width_stretch = biot ? 1.0 - kNu * (lambda - 1.0)                                       // T22 = 0
                                    : std::sqrt(1.0 - kNu * (lambda * lambda - 1.0));                  // S22 = 0
  for (int j = 0; j <= ny; ++j) CHECK(membrane.positions()[j * (nx + 1) + nx].x() == Approx(lambda * L).epsilon(1e-6));
  CHECK(membrane.positions()[ny * (nx + 1)].y() == Approx(width_stretch * W).epsilon(1e-6));
  CHECK(membrane.kinetic_energy() < 1e-12);
}
