#include "linalg/sparse_solver.hpp"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <chrono>
#include <string>

#include "core/error.hpp"

namespace flexmem::linalg {

struct CholeskySolver::Impl {
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
};

CholeskySolver::CholeskySolver(Ordering ordering) : impl_(std::make_unique<Impl>()), ordering_(ordering) {
  cholmod_common& c = impl_->llt.cholmod();
  c.print = 0;  // failures become flexmem::Error, not stderr noise
  if (ordering != Ordering::automatic) {
    c.nmethods = 1;
    c.method[0].ordering = ordering == Ordering::amd ? CHOLMOD_AMD : CHOLMOD_METIS;
    c.postorder = 1;
  }
}
CholeskySolver::~CholeskySolver() = default;

namespace {

// Node-graph nested dissection (cholmod_metis) expanded to dofs: order[k] = dof placed k-th.
std::vector<int> grouped_metis_order(const SparseMatrix& K, const std::vector<int>& groups, cholmod_common& c) {
  const int n = static_cast<int>(K.rows());
  int nodes = 0;
  for (int g : groups) nodes = std::max(nodes, g + 1);
  std::vector<std::vector<int>> adjacent(nodes);
  for (int j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(K, j); it; ++it)
      if (groups[it.row()] > groups[j]) adjacent[groups[j]].push_back(groups[it.row()]);
  std::size_t nnz = 0;
  for (auto& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    nnz += a.size() + 1;
  }
  cholmod_sparse* A = cholmod_allocate_sparse(nodes, nodes, nnz, 1, 1, -1, CHOLMOD_PATTERN, &c);  // lower part
  if (!A) throw Error("CHOLMOD: out of memory building the node graph");
  auto* Ap = static_cast<int*>(A->p);
  auto* Ai = static_cast<int*>(A->i);
  int k = 0;
  for (int j = 0; j < nodes; ++j) {
    Ap[j] = k;
    Ai[k++] = j;
    for (int i : adjacent[j]) Ai[k++] = i;
  }
  Ap[nodes] = k;
  std::vector<int> node_perm(nodes);
  const int ok = cholmod_metis(A, nullptr, 0, 1, node_perm.data(), &c);
  cholmod_free_sparse(&A, &c);
  if (!ok) throw Error("CHOLMOD: METIS ordering of the node graph failed");
  std::vector<std::vector<int>> members(nodes);
  for (int i = 0; i < n; ++i) members[groups[i]].push_back(i);
  std::vector<int> order;
  order.reserve(n);
  for (int g : node_perm)
    for (int i : members[g]) order.push_back(i);
  return order;
}

}  // namespace

void CholeskySolver::factorize(const SparseMatrix& K, const std::vector<int>* groups) {
  const auto t0 = std::chrono::steady_clock::now();
  cholmod_common& c = impl_->llt.cholmod();
  permuted_ = groups != nullptr && ordering_ == Ordering::metis;
  SparseMatrix permuted;
  if (permuted_) {
    const std::vector<int> order = grouped_metis_order(K, *groups, c);
    permutation_.resize(static_cast<int>(K.rows()));
    for (int k = 0; k < static_cast<int>(order.size()); ++k) permutation_.indices()(order[k]) = k;
    permuted = K.twistedBy(permutation_);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;  // already ordered; CHOLMOD still postorders its supernodes
  }
  const SparseMatrix& A = permuted_ ? permuted : K;
  impl_->llt.analyzePattern(A);
  const auto t1 = std::chrono::steady_clock::now();
  impl_->llt.factorize(A);
  const auto t2 = std::chrono::steady_clock::now();
  analyse_seconds_ = std::chrono::duration<double>(t1 - t0).count();
  factorize_seconds_ = std::chrono::duration<double>(t2 - t1).count();
  if (impl_->llt.info() != Eigen::Success) {
    throw Error("CHOLMOD: the stiffness matrix (" + std::to_string(K.rows()) +
                " dofs) is not positive definite: a mechanism or rigid-body mode is not restrained");
  }
}

Eigen::VectorXd CholeskySolver::solve(const Eigen::VectorXd& rhs) const {
  Eigen::VectorXd x = permuted_ ? Eigen::VectorXd(permutation_.transpose() * impl_->llt.solve(permutation_ * rhs))
                                : Eigen::VectorXd(impl_->llt.solve(rhs));
  if (impl_->llt.info() != Eigen::Success) throw Error("CHOLMOD: solve failed");
  return x;
}

StaticSolution solve_static(const SparseMatrix& K, const Eigen::VectorXd& f, const std::vector<PrescribedDof>& prescribed,
                            Ordering ordering, int dofs_per_node) {
  const ReducedSystem reduced = reduce(K, f, prescribed);
  CholeskySolver solver(ordering);
  if (dofs_per_node > 1) {
    std::vector<int> groups(reduced.free_dofs.size());
    for (std::size_t k = 0; k < groups.size(); ++k) groups[k] = reduced.free_dofs[k] / dofs_per_node;
    solver.factorize(reduced.stiffness, &groups);
  } else {
    solver.factorize(reduced.stiffness);
  }
  StaticSolution s;
  s.analyse_seconds = solver.analyse_seconds();
  s.factorize_seconds = solver.factorize_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::VectorXd uf = solver.solve(reduced.load);
  s.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double fnorm = reduced.load.norm();
  s.residual = fnorm > 0.0 ? (reduced.stiffness * uf - reduced.load).norm() / fnorm : 0.0;
  s.displacements = expand(reduced, uf, static_cast<int>(K.rows()));
  s.prescribed_dofs = reduced.fixed_dofs;
  s.reactions = reactions(K, f, reduced, s.displacements);
  return s;
}

}  // namespace flexmem::linalg
