#include "triaxial/fabric.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace flexmem::triaxial {

Eigen::Matrix3d fabric_tensor(const std::vector<Eigen::Vector3d>& normals) {
  if (normals.empty()) throw Error("fabric tensor: no contact normals (the specimen has no contacts)");
  Eigen::Matrix3d phi = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const double len2 = normals[k].squaredNorm();
    if (!(len2 > 0.0) || !std::isfinite(len2)) {
      throw Error("fabric tensor: contact normal " + std::to_string(k) + " is zero or not finite");
    }
    phi += normals[k] * normals[k].transpose() / len2;
  }
  return phi / static_cast<double>(normals.size());  // Eq. 32
}

PrincipalFabric principal_fabric(const Eigen::Matrix3d& fabric) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(fabric);  // ascending eigenvalues
  PrincipalFabric out;
  for (int k = 0; k < 3; ++k) {
    out.values[k] = solver.eigenvalues()[2 - k];
    out.vectors.col(k) = solver.eigenvectors().col(2 - k);
  }
  return out;
}

double anisotropy_degree(const Eigen::Matrix3d& fabric) {
  const double d = fabric(0, 0) + fabric(1, 1) - 2.0 * fabric(2, 2);
  return 15.0 * d / (5.0 * d - 8.0);  // Eq. 42
}

Eigen::Matrix3d fabric_of_anisotropy(double a) {
  if (!(std::abs(a) < 3.0)) throw Error("anisotropy degree a = " + std::to_string(a) + " must lie in (-3, 3)");
  const double horizontal = (3.0 * a - 5.0) / (5.0 * (a - 3.0));  // Eq. 39
  const double vertical = -(5.0 + a) / (5.0 * (a - 3.0));
  return Eigen::Vector3d(horizontal, horizontal, vertical).asDiagonal();
}

ForcePdf normal_force_pdf(const std::vector<double>& normal_forces, int bins, double max_ratio) {
  if (bins < 1) throw Error("force PDF: bins = " + std::to_string(bins) + " must be >= 1");
  if (!(max_ratio > 0.0)) throw Error("force PDF: max_ratio = " + std::to_string(max_ratio) + " must be > 0");
  ForcePdf out;
  double sum = 0.0;
  for (double f : normal_forces)
    if (f > 0.0) sum += f, ++out.contacts;
  if (out.contacts == 0) throw Error("force PDF: no contact carries a compressive normal force");
  out.mean_force = sum / out.contacts;
  const double width = max_ratio / bins;
  out.bin_edges.resize(bins + 1);
  for (int i = 0; i <= bins; ++i) out.bin_edges[i] = i * width;
  std::vector<int> count(bins, 0);
  for (double f : normal_forces) {
    if (!(f > 0.0)) continue;
    const double ratio = f / out.mean_force;
    if (ratio > max_ratio) {
      ++out.beyond;
      continue;
    }
    ++count[std::min(bins - 1, static_cast<int>(ratio / width))];
  }
  out.density.resize(bins);
  for (int i = 0; i < bins; ++i) out.density[i] = count[i] / (out.contacts * width);
  return out;
}

CoordinationNumber coordination_number(const std::vector<std::array<int, 2>>& contacts, int particle_count) {
  if (particle_count < 1) throw Error("coordination number: particle count " + std::to_string(particle_count) + " must be >= 1");
  std::vector<int> per_particle(particle_count, 0);
  for (const auto& c : contacts) {
    for (int v : c) {
      if (v >= particle_count) {
        throw Error("coordination number: contact particle " + std::to_string(v) + " is outside 0.." +
                    std::to_string(particle_count - 1));
      }
      if (v >= 0) ++per_particle[v];
    }
  }
  CoordinationNumber out;
  long total = 0, mechanical_total = 0;
  for (int n : per_particle) {
    total += n;
    if (n >= 2) mechanical_total += n;
    else ++out.rattlers;
  }
  out.mean = static_cast<double>(total) / particle_count;
  const int carrying = particle_count - out.rattlers;
  out.mechanical = carrying > 0 ? static_cast<double>(mechanical_total) / carrying : 0.0;
  return out;
}

}  // namespace flexmem::triaxial
