// Total-Lagrangian SVK membrane triangle (frame invariance: test_membrane_law.cpp): consistency of force and
// tangent with the energy (finite differences), small-strain limit = linear CST, and a
// large uniaxial stretch against the hand-derived SVK stress.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "fem/cst.hpp"
#include "fem/membrane_material.hpp"
#include "fem/membrane_svk.hpp"
#include "tests/fem/membrane_triangle_fixture.hpp"

using namespace flexmem::fem;
using Eigen::Vector3d;

namespace {

const double kE = flexmem::testing::kMembraneE, kNu = flexmem::testing::kMembraneNu, kT = flexmem::testing::kMembraneT;
const std::array<Vector3d, 3>& kReference = flexmem::testing::kTiltedTriangle;

std::array<Vector3d, 3> deformed() {
  return {kReference[0] + Vector3d(1e-5, -2e-5, 3e-5), kReference[1] + Vector3d(6e-5, 1e-5, -2e-5),
          kReference[2] + Vector3d(-3e-5, 7e-5, 1e-5)};
}

}  // namespace

TEST_CASE("svk membrane: force is minus the energy gradient, tangent is the force derivative", "[fem][svk]") {
  const SvkTriangle element = make_svk_triangle(kReference[0], kReference[1], kReference[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  const auto x = deformed();
  const SvkResponse r = svk_response(element, C, kT, x);
  const Eigen::Matrix<double, 9, 9> K = svk_tangent(element, C, kT, x);
  const double h = 1e-9;
  for (int node = 0; node < 3; ++node) {
    for (int axis = 0; axis < 3; ++axis) {
      auto plus = x, minus = x;
      plus[node][axis] += h;
      minus[node][axis] -= h;
      const SvkResponse rp = svk_response(element, C, kT, plus), rm = svk_response(element, C, kT, minus);
      const double gradient = (rp.energy - rm.energy) / (2 * h);
      CHECK(-r.force[node][axis] == Approx(gradient).epsilon(1e-6).margin(1e-9));
      for (int k = 0; k < 3; ++k) {
        const Vector3d dforce = (rp.force[k] - rm.force[k]) / (2 * h);
        for (int c = 0; c < 3; ++c) CHECK(K(3 * k + c, 3 * node + axis) == Approx(-dforce[c]).epsilon(1e-5).margin(1e-3));
      }
    }
  }
  CHECK((K - K.transpose()).norm() < 1e-9 * K.norm());  // hyperelastic: symmetric tangent
}

TEST_CASE("svk membrane: small displacements give the linear CST forces", "[fem][svk]") {
  const SvkTriangle element = make_svk_triangle(kReference[0], kReference[1], kReference[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  const TriangleFrame frame = make_triangle_frame(kReference[0], kReference[1], kReference[2]);
  const Eigen::Matrix<double, 6, 6> k_local = cst_stiffness(frame, C, kT);
  // In-plane displacement of size 1e-9 m: geometric nonlinearity is O(1e-6) relative.
  Eigen::Matrix<double, 6, 1> u_local;
  u_local << 1e-9, -2e-9, 3e-9, 1e-9, -1e-9, 2e-9;
  std::array<Vector3d, 3> x;
  for (int k = 0; k < 3; ++k) {
    x[k] = kReference[k] + frame.axes.transpose() * Vector3d(u_local[2 * k], u_local[2 * k + 1], 0.0);
  }
  const SvkResponse r = svk_response(element, C, kT, x);
  const Eigen::Matrix<double, 6, 1> f_linear = -k_local * u_local;
  const double scale = f_linear.cwiseAbs().maxCoeff();
  for (int k = 0; k < 3; ++k) {
    const Vector3d local = frame.axes * r.force[k];
    CHECK(local[0] == Approx(f_linear[2 * k]).margin(1e-5 * scale));
    CHECK(local[1] == Approx(f_linear[2 * k + 1]).margin(1e-5 * scale));
    CHECK(std::abs(local[2]) < 1e-5 * scale);
  }
}

TEST_CASE("svk membrane: uniaxial stretch lambda = 1.2 with free lateral sides", "[fem][svk]") {
  // Right triangle in the xy plane, stretched by 1.2 along x and by mu along y. The plane-stress
  // SVK law gives S22 = 0 when E22 = -nu E11, i.e. mu^2 = 1 - nu (lambda^2 - 1), and then
  // S11 = E_young * E11 with E11 = (lambda^2 - 1) / 2.
  const std::array<Vector3d, 3> X = {Vector3d(0, 0, 0), Vector3d(0.002, 0, 0), Vector3d(0, 0.002, 0)};
  const SvkTriangle element = make_svk_triangle(X[0], X[1], X[2]);
  const Eigen::Matrix3d C = plane_stress_matrix(kE, kNu);
  const double lambda = 1.2, mu = std::sqrt(1.0 - kNu * (lambda * lambda - 1.0));
  std::array<Vector3d, 3> x;
  for (int k = 0; k < 3; ++k) x[k] = Vector3d(lambda * X[k].x(), mu * X[k].y(), 0.0);
  const SvkResponse r = svk_response(element, C, kT, x);
  const double E11 = 0.5 * (lambda * lambda - 1.0);
  CHECK(r.green_strain(0, 0) == Approx(E11).epsilon(1e-12));
  CHECK(r.second_stress(0, 0) == Approx(kE * E11).epsilon(1e-12));
  CHECK(std::abs(r.second_stress(1, 1)) < 1e-9 * kE);
  CHECK(r.energy == Approx(0.5 * kE * E11 * E11 * 2e-6 * kT).epsilon(1e-12));  // A0 = 2e-6 m^2
}
