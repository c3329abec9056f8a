#include "dem/membrane_stiffness.hpp"

#include <array>
#include <cmath>

#include "core/validate_value.hpp"
#include "dem/area_term.hpp"

namespace flexmem::dem {
namespace {

// Voigt rows of a bond: du_n / L = a . eps and du_s / L = b . eps (tangent s = n rotated by +90 deg).
Eigen::Vector3d normal_row(const Eigen::Vector2d& n) { return {n.x() * n.x(), n.y() * n.y(), n.x() * n.y()}; }
Eigen::Vector3d shear_row(const Eigen::Vector2d& n) {
  const Eigen::Vector2d s(-n.y(), n.x());
  return {s.x() * n.x(), s.y() * n.y(), 0.5 * (s.x() * n.y() + s.y() * n.x())};
}

}  // namespace

void validate_ball_membrane(double E, double nu, double t, bool area_term) {
  require_positive("membrane", "youngs", E, "Pa");
  require_positive("membrane", "thickness", t, "m");
  if (area_term) {
    membrane_lame(E, nu, t);
  } else if (!std::isfinite(nu) || nu <= -1.0 || nu > 1.0 / 3.0) {
    reject("membrane", "poisson", nu, "",
           "in (-1, 1/3] for the ball membrane without an area term (Ks < 0 above 1/3: a lattice of normal and shear"
           " springs cannot represent it); switch the area term on (area_term = auto or on, up to nu < 0.5) or use"
           " the fem model");
  }
}

double area_model_normal_stiffness(double E, double nu, double t) {
  return 4.0 * membrane_lame(E, nu, t).shear * t / std::sqrt(3.0);  // two triangles' shares, docs/area_term.md
}

double area_stiffness(double E, double nu, double t) {
  const MembraneLame lame = membrane_lame(E, nu, t);
  return (lame.lambda - lame.shear) * t;
}

double normal_stiffness(double E, double nu, double t) {
  validate_ball_membrane(E, nu, t);
  return E * t / (std::sqrt(3.0) * (1.0 - nu));  // Eq. 25
}

double shear_stiffness(double E, double nu, double t) {
  validate_ball_membrane(E, nu, t);
  return E * t * (1.0 - 3.0 * nu) / (std::sqrt(3.0) * (1.0 - nu * nu));  // Eq. 25
}

PlaneElasticity plane_stress_elasticity(double E, double nu) {
  const double f = E / (1.0 - nu * nu);
  PlaneElasticity C;  // Eq. 22, (2,2) entry corrected, docs/paper_errata.md
  C << f, f * nu, 0.0, f * nu, f, 0.0, 0.0, 0.0, f * (1.0 - nu) / 2.0;
  return C;
}

PlaneElasticity lattice_elasticity(double kn, double ks, double t, double L, double orientation, double k_area) {
  require_positive("membrane", "thickness", t, "m");
  require_positive("membrane", "bond-length", L, "m");
  const double cell_volume = std::sqrt(3.0) / 2.0 * L * L * t;  // Eq. 13 with L = 2r
  PlaneElasticity C = PlaneElasticity::Zero();
  for (int c = 0; c < 6; ++c) {
    const double phi = orientation + c * M_PI / 3.0;
    const Eigen::Vector2d n(std::cos(phi), std::sin(phi));
    const Eigen::Vector3d a = normal_row(n), b = shear_row(n);
    // Eq. 16: d^2 U^c / d eps^2 with U^c = L^2/4 (Kn (a.eps)^2 + Ks (b.eps)^2) (Eq. 11).
    C += (L * L / 2.0) * (kn * a * a.transpose() + ks * b * b.transpose());
  }
  // Area term: the cell holds two triangles (bonds c, c+1 and their third edge), dA = q . eps.
  for (int c = 0; c < 2; ++c) {
    const double phi = orientation + c * M_PI / 3.0;
    const std::array<Eigen::Vector2d, 3> x = {Eigen::Vector2d::Zero(), L * Eigen::Vector2d(std::cos(phi), std::sin(phi)),
                                              L * Eigen::Vector2d(std::cos(phi + M_PI / 3), std::sin(phi + M_PI / 3))};
    const double A0 = 0.5 * std::abs((x[1] - x[0]).x() * (x[2] - x[0]).y() - (x[1] - x[0]).y() * (x[2] - x[0]).x());
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d opposite = x[(k + 2) % 3] - x[(k + 1) % 3];
      const Eigen::Vector2d dA(-0.5 * opposite.y(), 0.5 * opposite.x());  // 1/2 n x (opposite edge), n = +z
      // u = eps . x: Voigt columns of the displacement of node k.
      q += Eigen::Vector3d(dA.x() * x[k].x(), dA.y() * x[k].y(), 0.5 * (dA.x() * x[k].y() + dA.y() * x[k].x()));
    }
    C += (k_area / A0) * q * q.transpose();
  }
  return C / cell_volume;
}

double bond_energy_uniform_strain(double kn, double ks, const Eigen::Vector2d& bond, const Eigen::Vector3d& strain) {
  const double L = bond.norm();
  const Eigen::Vector2d n = bond / L;
  const double dn = L * normal_row(n).dot(strain), ds = L * shear_row(n).dot(strain);
  return 0.5 * (kn * dn * dn + ks * ds * ds);  // Eq. 3, one bond
}

}  // namespace flexmem::dem
