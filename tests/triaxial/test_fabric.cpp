// Fabric tensor (Eq. 32), anisotropy degree (Eq. 42), force PDF and coordination number
// against exactly isotropic normal sets, samples drawn from Eq. 37, a brute-force minimisation
// of Eq. 40 and hand counts.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "triaxial/fabric.hpp"
#include "core/error.hpp"

namespace flexmem::dem {}
using namespace flexmem::dem;
using namespace flexmem::triaxial;
using Eigen::Vector3d;

namespace {

// Contact normals with density Eq. 37 by rejection on u = cos(gamma); beta uniform.
std::vector<Vector3d> sample_eq37(double a, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return (rng() >> 11) * 0x1.0p-53; };  // portable, unlike std::uniform_real_distribution
  std::vector<Vector3d> out;
  while (static_cast<int>(out.size()) < n) {
    const double u = 2.0 * uniform() - 1.0;
    // E(gamma) sin(gamma) d gamma = E du; E is proportional to 1 + a cos(2 gamma) = 1 + a (2u^2 - 1).
    if (uniform() * (1.0 + std::abs(a)) > 1.0 + a * (2.0 * u * u - 1.0)) continue;
    const double beta = 2.0 * M_PI * uniform(), s = std::sqrt(1.0 - u * u);
    out.emplace_back(s * std::cos(beta), s * std::sin(beta), u);
  }
  return out;
}

}  // namespace

TEST_CASE("fabric: exactly isotropic sets give phi = I/3, trace 1, a = 0", "[fabric]") {
  std::vector<Vector3d> axes{{1, 0, 0}, {-1, 0, 0}, {0, 2, 0}, {0, -1, 0}, {0, 0, 3}, {0, 0, -1}};
  Eigen::Matrix3d phi = fabric_tensor(axes);
  CHECK((phi - Eigen::Matrix3d::Identity() / 3.0).norm() < 1e-15);
  CHECK(anisotropy_degree(phi) == Approx(0.0).margin(1e-15));

  // Icosahedron vertices (0, +-1, +-g) and cyclic permutations: a spherical 5-design.
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vector3d> ico;
  for (double s1 : {-1.0, 1.0})
    for (double s2 : {-1.0, 1.0}) {
      ico.emplace_back(0, s1, s2 * g);
      ico.emplace_back(s1, s2 * g, 0);
      ico.emplace_back(s2 * g, 0, s1);
    }
  phi = fabric_tensor(ico);
  CHECK(phi.trace() == Approx(1.0).epsilon(1e-15));
  CHECK((phi - Eigen::Matrix3d::Identity() / 3.0).norm() < 1e-15);
  CHECK(anisotropy_degree(phi) == Approx(0.0).margin(1e-14));
  const auto principal = principal_fabric(phi);
  CHECK(principal.values[0] == Approx(1.0 / 3.0));
}

TEST_CASE("fabric: random isotropic normals", "[fabric]") {
  const auto n = sample_eq37(0.0, 100000, 7);
  const auto phi = fabric_tensor(n);
  CHECK(phi.trace() == Approx(1.0).epsilon(1e-12));
  // phi_zz = mean(u^2) with var(u^2) = 4/45: standard error 9.4e-4, so a has standard error ~ 0.009.
  CHECK(std::abs(anisotropy_degree(phi)) < 0.04);
}

TEST_CASE("fabric: Eq. 39 by hand and Eq. 42 inverts it", "[fabric]") {
  // phi_zz = int cos^2 E dOmega = 3/(2(3-a)) int u^2 (1 + a(2u^2 - 1)) du = (5 + a) / (5 (3 - a)).
  const double a = 0.4;
  const Eigen::Matrix3d phi = fabric_of_anisotropy(a);
  CHECK(phi(2, 2) == Approx(5.4 / 13.0));
  CHECK(phi(0, 0) == Approx((1.0 - 5.4 / 13.0) / 2.0));
  for (double x : {-0.9, -0.3, 0.0, 0.25, 0.8}) CHECK(anisotropy_degree(fabric_of_anisotropy(x)) == Approx(x).margin(1e-14));
}

TEST_CASE("fabric: Eq. 42 is the least-squares minimiser of Eq. 40", "[fabric]") {
  // A fabric tensor that Eq. 39 cannot match exactly (phi_xx != phi_yy).
  Eigen::Matrix3d phi = Eigen::Vector3d(0.36, 0.26, 0.38).asDiagonal();
  auto S = [&](double a) {  // Eq. 40
    const double h = (3 * a - 5) / (5 * (a - 3)), v = -(5 + a) / (5 * (a - 3));
    return std::pow(phi(0, 0) - h, 2) + std::pow(phi(1, 1) - h, 2) + std::pow(phi(2, 2) - v, 2);
  };
  double best = -1.0, best_s = 1e300;
  for (double x = -1.0; x <= 1.0; x += 1e-6)
    if (S(x) < best_s) best_s = S(x), best = x;
  CHECK(anisotropy_degree(phi) == Approx(best).margin(2e-6));
}

TEST_CASE("fabric: Eq. 42 recovers a from normals sampled from Eq. 37", "[fabric]") {
  for (double a : {-0.5, 0.3, 0.7}) {
    const auto phi = fabric_tensor(sample_eq37(a, 200000, 11));
    CHECK(anisotropy_degree(phi) == Approx(a).margin(0.03));
    const auto principal = principal_fabric(phi);
    // The principal value along the axis is the largest for a > 0 and the smallest for a < 0.
    const int axial = a > 0 ? 0 : 2;
    CHECK(std::abs(principal.vectors.col(axial).z()) > 0.99);
    CHECK(principal.values.sum() == Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("fabric: principal values of a rotated tensor", "[fabric]") {
  const Eigen::Matrix3d d = Eigen::Vector3d(0.5, 0.3, 0.2).asDiagonal();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const auto p = principal_fabric(rot * d * rot.transpose());
  CHECK(p.values[0] == Approx(0.5));
  CHECK(p.values[1] == Approx(0.3));
  CHECK(p.values[2] == Approx(0.2));
  CHECK(std::abs(p.vectors.col(0).dot(rot.col(0))) == Approx(1.0));
  CHECK_THROWS_AS(fabric_tensor({}), flexmem::Error);
  CHECK_THROWS_AS(fabric_tensor({Vector3d::Zero()}), flexmem::Error);
}

TEST_CASE("fabric: normal force PDF", "[fabric]") {
  // Hand count: compressive forces 1, 2, 3 (mean 2) -> ratios 0.5, 1, 1.5; zero and tension ignored.
  auto pdf = normal_force_pdf({1.0, 2.0, 3.0, 0.0, -1.0}, 3, 3.0);
  CHECK(pdf.mean_force == Approx(2.0));
  CHECK(pdf.contacts == 3);
  CHECK(pdf.density[0] == Approx(1.0 / 3.0));
  CHECK(pdf.density[1] == Approx(2.0 / 3.0));
  CHECK(pdf.density[2] == 0.0);

  // Exponential forces: f / <f> has density exp(-x); bin averages of exp(-x) over [x0, x0 + w].
  std::mt19937_64 rng(3);
  std::vector<double> f(400000);
  for (auto& x : f) x = -std::log(1.0 - (rng() >> 11) * 0x1.0p-53) * 150.0;
  pdf = normal_force_pdf(f, 20, 4.0);
  double integral = 0.0;
  for (int i = 0; i < 20; ++i) {
    const double x0 = pdf.bin_edges[i], w = pdf.bin_edges[i + 1] - x0;
    CHECK(pdf.density[i] == Approx((std::exp(-x0) - std::exp(-x0 - w)) / w).epsilon(0.06));
    integral += pdf.density[i] * w;
  }
  CHECK(integral + static_cast<double>(pdf.beyond) / pdf.contacts == Approx(1.0).epsilon(1e-12));
  CHECK(static_cast<double>(pdf.beyond) / pdf.contacts == Approx(std::exp(-4.0)).epsilon(0.05));
  CHECK_THROWS_AS(normal_force_pdf({0.0, -1.0}, 10, 5.0), flexmem::Error);
}

TEST_CASE("fabric: coordination number", "[fabric]") {
  // Simple cubic 3x3x3 lattice with face contacts: 3 directions x 2 x 3 x 3 = 54 contacts, Z = 108 / 27 = 4.
  auto id = [](int i, int j, int k) { return i + 3 * j + 9 * k; };
  std::vector<std::array<int, 2>> c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        if (i < 2) c.push_back({id(i, j, k), id(i + 1, j, k)});
        if (j < 2) c.push_back({id(i, j, k), id(i, j + 1, k)});
        if (k < 2) c.push_back({id(i, j, k), id(i, j, k + 1)});
      }
  REQUIRE(c.size() == 54);
  auto z = coordination_number(c, 27);
  CHECK(z.mean == Approx(4.0));
  CHECK(z.mechanical == Approx(4.0));
  CHECK(z.rattlers == 0);
  // Two more particles: one free (rattler), one touching only a wall (rattler, 1 contact).
  c.push_back({28, -1});
  z = coordination_number(c, 29);
  CHECK(z.mean == Approx(109.0 / 29.0));
  CHECK(z.mechanical == Approx(4.0));
  CHECK(z.rattlers == 2);
  CHECK_THROWS_AS(coordination_number({{0, 5}}, 3), flexmem::Error);
}
