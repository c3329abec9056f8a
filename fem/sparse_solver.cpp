#include "fem/sparse_solver.hpp"

#include <Eigen/CholmodSupport>
#include <chrono>
#include <string>

#include "meshes/error.hpp"

namespace flexmem::fem {

struct CholeskySolver::Impl {
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt;
};

CholeskySolver::CholeskySolver(Ordering ordering) : impl_(std::make_unique<Impl>()) {
  cholmod_common& c = impl_->llt.cholmod();
  if (ordering != Ordering::automatic) {
    c.nmethods = 1;
    c.method[0].ordering = ordering == Ordering::amd ? CHOLMOD_AMD : CHOLMOD_METIS;
    c.postorder = 1;
  }
}
CholeskySolver::~CholeskySolver() = default;

void CholeskySolver::factorize(const SparseMatrix& K) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->llt.analyzePattern(K);
  const auto t1 = std::chrono::steady_clock::now();
  impl_->llt.factorize(K);
  const auto t2 = std::chrono::steady_clock::now();
  analyse_seconds_ = std::chrono::duration<double>(t1 - t0).count();
  factorize_seconds_ = std::chrono::duration<double>(t2 - t1).count();
  if (impl_->llt.info() != Eigen::Success) {
    throw Error("CHOLMOD: the stiffness matrix (" + std::to_string(K.rows()) +
                " dofs) is not positive definite: a mechanism or rigid-body mode is not restrained");
  }
}

Eigen::VectorXd CholeskySolver::solve(const Eigen::VectorXd& rhs) const {
  Eigen::VectorXd x = impl_->llt.solve(rhs);
  if (impl_->llt.info() != Eigen::Success) throw Error("CHOLMOD: solve failed");
  return x;
}

StaticSolution solve_static(const SparseMatrix& K, const Eigen::VectorXd& f, const std::vector<PrescribedDof>& prescribed,
                            Ordering ordering) {
  const ReducedSystem reduced = reduce(K, f, prescribed);
  CholeskySolver solver(ordering);
  solver.factorize(reduced.stiffness);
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

}  // namespace flexmem::fem
