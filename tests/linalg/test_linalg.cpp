// Sparse assembly, Dirichlet elimination and the CHOLMOD solve on a spring chain whose answer is
// known by hand: n equal springs k in series, node 0 fixed, force F at the free end, so
// u_i = i F / k and the reaction at node 0 is -F.
#include <catch2/catch.hpp>

#include <algorithm>

#include "core/error.hpp"
#include "linalg/block_sparse.hpp"
#include "linalg/dirichlet.hpp"
#include "linalg/sparse_solver.hpp"

using namespace flexmem::linalg;

namespace {

// Stiffness of `springs` springs of stiffness k between nodes i and i + 1 (one dof per node).
SparseMatrix chain_stiffness(int springs, double k) {
  const int nodes = springs + 1;
  std::vector<std::vector<int>> adjacency(nodes);
  for (int i = 0; i < springs; ++i) {
    adjacency[i].push_back(i + 1);
    adjacency[i + 1].push_back(i);
  }
  for (auto& a : adjacency) std::sort(a.begin(), a.end());
  BlockSparseBuilder builder(adjacency, 1);
  const Eigen::MatrixXd kk = Eigen::MatrixXd::Constant(1, 1, k), mk = Eigen::MatrixXd::Constant(1, 1, -k);
  for (int i = 0; i < springs; ++i) {
    builder.add(i, i, kk);
    builder.add(i + 1, i + 1, kk);
    builder.add(i, i + 1, mk);
    builder.add(i + 1, i, mk);
  }
  return builder.build();
}

}  // namespace

TEST_CASE("block-sparse builder: a spring chain has k(2, -1) rows and symmetric storage", "[linalg]") {
  const SparseMatrix K = chain_stiffness(4, 3.0);
  REQUIRE(K.rows() == 5);
  CHECK(K.nonZeros() == 5 + 2 * 4);  // diagonal + both off-diagonals
  CHECK(K.coeff(0, 0) == 3.0);       // end node: one spring
  CHECK(K.coeff(2, 2) == 6.0);       // interior node: two springs
  CHECK(K.coeff(2, 3) == -3.0);
  CHECK(K.coeff(3, 2) == -3.0);
  CHECK(K.coeff(0, 2) == 0.0);
}

TEST_CASE("static solve: spring chain end displacement i F / k, reaction -F", "[linalg]") {
  const int springs = 50;
  const double k = 2.0e3, F = 7.0;  // N/m, N
  const SparseMatrix K = chain_stiffness(springs, k);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(springs + 1);
  f[springs] = F;
  const StaticSolution s = solve_static(K, f, {{0, 0.0}});
  for (int i = 0; i <= springs; ++i) CHECK(s.displacements[i] == Approx(i * F / k).epsilon(1e-12));
  REQUIRE(s.reactions.size() == 1);
  CHECK(s.reactions[0] == Approx(-F).epsilon(1e-12));
  CHECK(s.residual < 1e-12);
}

TEST_CASE("static solve: a prescribed end displacement stretches the chain uniformly", "[linalg]") {
  // Both ends prescribed (0 and d): every spring carries k d / n, u_i = i d / n.
  const int springs = 8;
  const double k = 5.0, d = 0.02;
  const StaticSolution s = solve_static(chain_stiffness(springs, k), Eigen::VectorXd::Zero(springs + 1), {{0, 0.0}, {springs, d}});
  for (int i = 0; i <= springs; ++i) CHECK(s.displacements[i] == Approx(i * d / springs).margin(1e-15));
  CHECK(s.reactions[1] == Approx(k * d / springs).epsilon(1e-12));
}

TEST_CASE("Dirichlet elimination rejects a repeated or out-of-range dof, an unheld node is a mechanism", "[linalg]") {
  const SparseMatrix K = chain_stiffness(3, 1.0);
  const Eigen::VectorXd f = Eigen::VectorXd::Zero(4);
  CHECK_THROWS_AS(reduce(K, f, {{1, 0.0}, {1, 0.0}}), flexmem::Error);
  CHECK_THROWS_AS(reduce(K, f, {{4, 0.0}}), flexmem::Error);
  // A node that no spring holds has an exactly zero pivot (a free chain's pivot is only round-off small).
  BlockSparseBuilder loose({{}, {}}, 1);
  loose.add(0, 0, Eigen::MatrixXd::Constant(1, 1, 1.0));
  CHECK_THROWS_WITH(solve_static(loose.build(), Eigen::VectorXd::Ones(2), {}), Catch::Contains("not positive definite"));
}
