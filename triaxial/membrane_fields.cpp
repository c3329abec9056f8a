#include "triaxial/membrane_fields.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "fem/membrane_law.hpp"
#include "fem/membrane_svk.hpp"
#include "fem/triangle_frame.hpp"

namespace flexmem::triaxial {
namespace {

using Vec3 = Eigen::Vector3d;

std::vector<Vec3> difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  std::vector<Vec3> d(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) d[k] = a[k] - b[k];
  return d;
}

// Unit in-plane direction of `global` in the triangle's local frame (zero if normal to the plane).
Eigen::Vector2d in_plane(const fem::TriangleFrame& frame, const Vec3& global) {
  const Eigen::Vector2d v((frame.axes.row(0) * global).value(), (frame.axes.row(1) * global).value());
  const double n = v.norm();
  return n > 0.0 ? Eigen::Vector2d(v / n) : Eigen::Vector2d::Zero();
}

}  // namespace

MembraneFields membrane_fields(const std::vector<std::array<int, 3>>& tri, const std::vector<Vec3>& X,
                               const std::vector<Vec3>& shear_start, const std::vector<Vec3>& x,
                               const std::vector<Vec3>& contact_force, const fem::MembraneMaterial& material,
                               fem::MembraneLaw law) {
  const std::size_t n = x.size();
  if (X.size() != n || (!shear_start.empty() && shear_start.size() != n) ||
      (!contact_force.empty() && contact_force.size() != n)) {
    throw Error("membrane fields: " + std::to_string(n) + " current nodes but " + std::to_string(X.size()) + " reference, " +
                std::to_string(shear_start.size()) + " shear-start and " + std::to_string(contact_force.size()) +
                " contact-force entries");
  }
  MembraneFields f;
  f.displacement_install = difference(x, X);
  if (!shear_start.empty()) f.displacement_shear = difference(x, shear_start);

  const Eigen::Matrix3d elasticity = fem::plane_stress_matrix(material.youngs_modulus, material.poisson_ratio);
  const double t = material.thickness;
  const std::size_t m = tri.size();
  for (auto* v : {&f.strain_major, &f.strain_minor, &f.strain_hoop, &f.strain_axial, &f.tension_major, &f.tension_minor,
                  &f.tension_hoop, &f.tension_axial})
    v->resize(m);
  std::vector<Vec3> node_normal(n, Vec3::Zero());
  std::vector<double> node_area(n, 0.0);
  for (std::size_t e = 0; e < m; ++e) {
    const auto& [a, b, c] = tri[e];
    // The SVK triangle's reference frame is make_triangle_frame's: project the cylinder directions on it.
    const fem::TriangleFrame frame = fem::make_triangle_frame(X[a], X[b], X[c]);
    const fem::SvkTriangle element = fem::make_svk_triangle(X[a], X[b], X[c]);
    const fem::SvkResponse r = fem::membrane_response(law, element, elasticity, t, {x[a], x[b], x[c]});
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> strain(r.green_strain, Eigen::EigenvaluesOnly);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> stress(r.second_stress, Eigen::EigenvaluesOnly);
    f.strain_major[e] = strain.eigenvalues()[1];
    f.strain_minor[e] = strain.eigenvalues()[0];
    f.tension_major[e] = t * stress.eigenvalues()[1];
    f.tension_minor[e] = t * stress.eigenvalues()[0];
    const Vec3 centroid = (X[a] + X[b] + X[c]) / 3.0;
    const Eigen::Vector2d hoop = in_plane(frame, Vec3(-centroid.y(), centroid.x(), 0.0));
    const Eigen::Vector2d axial = in_plane(frame, Vec3::UnitZ());
    f.strain_hoop[e] = hoop.dot(r.green_strain * hoop);
    f.strain_axial[e] = axial.dot(r.green_strain * axial);
    f.tension_hoop[e] = t * hoop.dot(r.second_stress * hoop);
    f.tension_axial[e] = t * axial.dot(r.second_stress * axial);
    // Current area and normal, turned away from the axis, shared a third to each node.
    Vec3 normal = 0.5 * (x[b] - x[a]).cross(x[c] - x[a]);
    const Vec3 mid = (x[a] + x[b] + x[c]) / 3.0;
    if (normal.dot(Vec3(mid.x(), mid.y(), 0.0)) < 0.0) normal = -normal;
    for (int k : {a, b, c}) {
      node_normal[k] += normal;
      node_area[k] += normal.norm() / 3.0;
    }
  }
  if (!contact_force.empty()) {
    f.contact_force.resize(n);
    for (std::size_t k = 0; k < n; ++k) f.contact_force[k] = -contact_force[k];
    f.contact_pressure.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const double nn = node_normal[k].norm();
      if (nn > 0.0 && node_area[k] > 0.0) f.contact_pressure[k] = contact_force[k].dot(node_normal[k] / nn) / node_area[k];
    }
  }
  return f;
}

}  // namespace flexmem::triaxial
