#include "linalg/dirichlet.hpp"

#include <string>

#include "core/error.hpp"

namespace flexmem::linalg {

ReducedSystem reduce(const SparseMatrix& K, const Eigen::VectorXd& f, const std::vector<PrescribedDof>& prescribed) {
  const int n = static_cast<int>(K.rows());
  std::vector<int> index(n, 0);  // >= 0: reduced index; -1: fixed
  ReducedSystem r;
  r.fixed_values.resize(static_cast<int>(prescribed.size()));
  std::vector<double> value(n, 0.0);
  for (std::size_t k = 0; k < prescribed.size(); ++k) {
    const PrescribedDof& p = prescribed[k];
    if (p.dof < 0 || p.dof >= n) throw Error("prescribed dof " + std::to_string(p.dof) + " is outside 0.." + std::to_string(n - 1));
    if (index[p.dof] < 0) throw Error("dof " + std::to_string(p.dof) + " is prescribed twice");
    index[p.dof] = -1;
    value[p.dof] = p.value;
    r.fixed_dofs.push_back(p.dof);
    r.fixed_values(static_cast<int>(k)) = p.value;
  }
  for (int i = 0; i < n; ++i) {
    if (index[i] < 0) continue;
    index[i] = static_cast<int>(r.free_dofs.size());
    r.free_dofs.push_back(i);
  }
  const int m = static_cast<int>(r.free_dofs.size());
  r.load.resize(m);
  for (int k = 0; k < m; ++k) r.load(k) = f(r.free_dofs[k]);
  std::vector<int> outer(static_cast<std::size_t>(m) + 1, 0), inner;
  std::vector<double> values;
  inner.reserve(static_cast<std::size_t>(K.nonZeros()));
  values.reserve(static_cast<std::size_t>(K.nonZeros()));
  for (int j = 0; j < n; ++j) {
    if (index[j] < 0) {
      if (value[j] != 0.0)  // move K_fc u_c to the right-hand side
        for (SparseMatrix::InnerIterator it(K, j); it; ++it)
          if (index[it.row()] >= 0) r.load(index[it.row()]) -= it.value() * value[j];
      continue;
    }
    for (SparseMatrix::InnerIterator it(K, j); it; ++it) {
      if (index[it.row()] < 0) continue;
      inner.push_back(index[it.row()]);
      values.push_back(it.value());
    }
    outer[index[j] + 1] = static_cast<int>(inner.size());
  }
  r.stiffness = Eigen::Map<const SparseMatrix>(m, m, static_cast<int>(values.size()), outer.data(), inner.data(),
                                               values.data());
  return r;
}

Eigen::VectorXd expand(const ReducedSystem& r, const Eigen::VectorXd& uf, int dofs) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(dofs);
  for (std::size_t k = 0; k < r.free_dofs.size(); ++k) u(r.free_dofs[k]) = uf(static_cast<int>(k));
  for (std::size_t k = 0; k < r.fixed_dofs.size(); ++k) u(r.fixed_dofs[k]) = r.fixed_values(static_cast<int>(k));
  return u;
}

Eigen::VectorXd reactions(const SparseMatrix& K, const Eigen::VectorXd& f, const ReducedSystem& r,
                          const Eigen::VectorXd& u) {
  Eigen::VectorXd out(static_cast<int>(r.fixed_dofs.size()));
  for (std::size_t k = 0; k < r.fixed_dofs.size(); ++k) {
    const int c = r.fixed_dofs[k];
    double s = 0.0;
    for (SparseMatrix::InnerIterator it(K, c); it; ++it) s += it.value() * u(it.row());  // row c = column c (symmetric)
    out(static_cast<int>(k)) = s - f(c);
  }
  return out;
}

}  // namespace flexmem::linalg
