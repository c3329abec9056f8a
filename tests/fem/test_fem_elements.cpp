// CST membrane and DKT plate elements, assembly in node frames, patch tests and a plate
// benchmark against closed-form numbers.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/assembly.hpp"
#include "fem/cst.hpp"
#include "fem/dkt.hpp"
#include "linalg/sparse_solver.hpp"
#include "fem/triangle_frame.hpp"
#include "core/error.hpp"

using namespace flexmem;

namespace {

// Structured triangulation of [0,a] x [0,b] (nx x ny cells, 2 triangles each); `jiggle` moves
// interior nodes to make the triangles irregular.
meshes::SurfaceMesh rectangle(int nx, int ny, double a, double b, double jiggle) {
  meshes::SurfaceMesh m;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      double x = a * i / nx, y = b * j / ny;
      if (i > 0 && i < nx && j > 0 && j < ny) {
        x += jiggle * a / nx * std::sin(3.7 * i + 1.3 * j);
        y += jiggle * b / ny * std::cos(2.1 * i - 0.7 * j);
      }
      m.nodes.emplace_back(x, y, 0.0);
    }
  }
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  return m;
}

bool on_edge(const Eigen::Vector3d& x, double a, double b) {
  return x.x() < 1e-12 || x.y() < 1e-12 || x.x() > a - 1e-12 || x.y() > b - 1e-12;
}

Eigen::Matrix3d plane_stress(double E, double nu) {  // written out independently of the library
  const double f = E / (1 - nu * nu);
  Eigen::Matrix3d C;
  C << f, f * nu, 0, f * nu, f, 0, 0, 0, f * (1 - nu) / 2;
  return C;
}

}  // namespace

TEST_CASE("CST: rigid-body modes carry no energy, uniform strain gives 1/2 eps C eps A t", "[fem][cst]") {
  const Eigen::Vector3d x0(0.1, 0.2, 0.3), x1(0.5, 0.1, 0.4), x2(0.2, 0.6, 0.1);
  const fem::TriangleFrame f = fem::make_triangle_frame(x0, x1, x2);
  const Eigen::Matrix3d C = plane_stress(2e6, 0.3);
  const Eigen::Matrix<double, 6, 6> k = fem::cst_stiffness(f, C, 1e-3);
  Eigen::Matrix<double, 6, 1> rigid;  // in-plane rotation about node 0
  for (int i = 0; i < 3; ++i) {
    rigid(2 * i) = -f.xy[i].y();
    rigid(2 * i + 1) = f.xy[i].x();
  }
  CHECK((k * rigid).norm() < 1e-9 * k.norm() * rigid.norm());
  const Eigen::Vector3d eps(1e-3, -2e-4, 5e-4);  // u = eps_xx x + gamma/2 y, v = gamma/2 x + eps_yy y
  Eigen::Matrix<double, 6, 1> q;
  for (int i = 0; i < 3; ++i) {
    q(2 * i) = eps(0) * f.xy[i].x() + 0.5 * eps(2) * f.xy[i].y();
    q(2 * i + 1) = 0.5 * eps(2) * f.xy[i].x() + eps(1) * f.xy[i].y();
  }
  CHECK(0.5 * q.dot(k * q) == Approx(0.5 * eps.dot(C * eps) * f.area * 1e-3).epsilon(1e-12));
}

TEST_CASE("CST energy on a hexagonal patch equals the continuum energy", "[fem][cst]") {
  // Equilateral lattice patch (the ball lattice's triangles), affine displacement u = eps x.
  meshes::SurfaceMesh m;
  const double L = 1e-3;
  const int n = 6;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.nodes.emplace_back(L * (i + 0.5 * j), L * std::sqrt(3.0) / 2 * j, 0.0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.triangles.push_back({a, a + 1, a + n + 1});
      m.triangles.push_back({a + 1, a + n + 2, a + n + 1});
    }
  }
  const fem::MembraneMaterial mat{2e6, 0.25, 5e-4};
  const Eigen::Matrix3d C = plane_stress(2e6, 0.25);
  const double area = 2 * n * n * std::sqrt(3.0) / 4 * L * L;
  for (const Eigen::Vector3d& eps : {Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(1e-3, -4e-4, 2.5e-3)}) {
    std::vector<Eigen::Vector3d> u;
    for (const auto& x : m.nodes)
      u.emplace_back(eps(0) * x.x() + 0.5 * eps(2) * x.y(), 0.5 * eps(2) * x.x() + eps(1) * x.y(), 0.0);
    CHECK(fem::membrane_strain_energy(m, mat, u) == Approx(0.5 * eps.dot(C * eps) * area * mat.thickness).epsilon(1e-12));
    // The assembled matrix gives the same number.
    const linalg::SparseMatrix K = fem::assemble_membrane_stiffness(m, mat, fem::global_frames(static_cast<int>(m.nodes.size())));
    Eigen::VectorXd q(3 * m.nodes.size());
    for (std::size_t i = 0; i < u.size(); ++i) q.segment<3>(3 * i) = u[i];
    CHECK(0.5 * q.dot(K * q) == Approx(0.5 * eps.dot(C * eps) * area * mat.thickness).epsilon(1e-12));
  }
}

TEST_CASE("Membrane patch test: irregular mesh, linear boundary displacement -> exact linear field", "[fem][patch]") {
  const meshes::SurfaceMesh m = rectangle(5, 4, 1.0, 0.8, 0.25);
  const int n = static_cast<int>(m.nodes.size());
  // Tilted frames on purpose: the dofs are components in an arbitrary per-node frame.
  fem::NodeFrames frames(n);
  for (int i = 0; i < n; ++i) {
    const double a = 0.3 * i;
    frames[i] << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  }
  const fem::MembraneMaterial mat{1e6, 0.3, 1e-3};
  const linalg::SparseMatrix K = fem::assemble_membrane_stiffness(m, mat, frames);
  auto exact = [](const Eigen::Vector3d& x) { return Eigen::Vector3d(1e-3 * x.x() + 2e-4 * x.y(), -3e-4 * x.x() + 5e-4 * x.y(), 0); };
  std::vector<linalg::PrescribedDof> fixed;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d u = frames[i].transpose() * exact(m.nodes[i]);
    const bool edge = on_edge(m.nodes[i], 1.0, 0.8);
    for (int k = 0; k < 3; ++k) {
      // Out-of-plane: a flat membrane has no stiffness there; the in-plane dofs of edge nodes carry the data.
      const bool normal = std::abs(frames[i].col(k).z()) > 0.5;
      if (edge || normal) fixed.push_back({3 * i + k, normal ? 0.0 : u(k)});
    }
  }
  const linalg::StaticSolution s = linalg::solve_static(K, Eigen::VectorXd::Zero(3 * n), fixed);
  double worst = 0.0;
  for (int i = 0; i < n; ++i)
    worst = std::max(worst, (frames[i] * s.displacements.segment<3>(3 * i) - exact(m.nodes[i])).norm());
  CHECK(worst < 1e-12);
  // Equilibrium: the reactions balance (no external load).
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < s.prescribed_dofs.size(); ++k) {
    const int dof = s.prescribed_dofs[k];
    total += frames[dof / 3].col(dof % 3) * s.reactions(static_cast<int>(k));
  }
  CHECK(total.norm() < 1e-9);
}

TEST_CASE("DKT: rigid modes free, constant-curvature patch test exact on an irregular mesh", "[fem][dkt]") {
  const meshes::SurfaceMesh m = rectangle(4, 4, 1.0, 1.0, 0.2);
  const int n = static_cast<int>(m.nodes.size());
  fem::NodeFrames frames(n);
  for (auto& f : frames) f << 0, 1, 0, 0, 0, 1, 1, 0, 0;  // columns: normal e_z, e_x, e_y
  const fem::MembraneMaterial mat{1e6, 0.3, 1e-2};
  const linalg::SparseMatrix K = fem::assemble_shell_stiffness(m, mat, frames);
  // Dofs per node: u_n (= w), u_x, u_y, phi_x, phi_y; Kirchhoff: w,x = -phi_y, w,y = phi_x.
  const double a = 2e-3, b = -1e-3, c = 3e-3;  // w = a x^2 + b x y + c y^2 (+ a rigid tilt)
  auto dofs = [&](const Eigen::Vector3d& x) {
    Eigen::Matrix<double, 5, 1> q;
    const double w = a * x.x() * x.x() + b * x.x() * x.y() + c * x.y() * x.y() + 1e-3 + 2e-3 * x.x() - 1e-3 * x.y();
    const double wx = 2 * a * x.x() + b * x.y() + 2e-3, wy = b * x.x() + 2 * c * x.y() - 1e-3;
    q << w, 0, 0, wy, -wx;
    return q;
  };
  std::vector<linalg::PrescribedDof> fixed;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 5, 1> q = dofs(m.nodes[i]);
    for (int k = 0; k < 5; ++k)
      if (on_edge(m.nodes[i], 1.0, 1.0) || k == 1 || k == 2) fixed.push_back({5 * i + k, q(k)});
  }
  const linalg::StaticSolution s = linalg::solve_static(K, Eigen::VectorXd::Zero(5 * n), fixed);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, (s.displacements.segment<5>(5 * i) - dofs(m.nodes[i])).cwiseAbs().maxCoeff());
  CHECK(worst < 1e-12);
  // Energy of the constant-curvature state: 1/2 kappa D kappa x area, kappa = (2a, 2c, 2b).
  const double D = 1e6 * 1e-6 / (12 * (1 - 0.09));
  const Eigen::Vector3d kappa(2 * a, 2 * c, 2 * b);
  Eigen::Matrix3d Dm;
  Dm << D, 0.3 * D, 0, 0.3 * D, D, 0, 0, 0, D * 0.35;
  CHECK(0.5 * s.displacements.dot(K * s.displacements) == Approx(0.5 * kappa.dot(Dm * kappa)).epsilon(1e-10));
}

TEST_CASE("DKT simply supported square plate under uniform load: w_max = 0.00406 q a^4 / D", "[fem][dkt]") {
  const int nel = 16;
  const double side = 1.0, t = 0.01, E = 1e9, nu = 0.3, q = 1e3;
  const meshes::SurfaceMesh m = rectangle(nel, nel, side, side, 0.0);
  const int n = static_cast<int>(m.nodes.size());
  fem::NodeFrames frames(n);
  for (auto& f : frames) f << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  const linalg::SparseMatrix K = fem::assemble_shell_stiffness(m, {E, nu, t}, frames);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(5 * n);
  for (const auto& tri : m.triangles) {
    const double area = 0.5 * (m.nodes[tri[1]] - m.nodes[tri[0]]).cross(m.nodes[tri[2]] - m.nodes[tri[0]]).norm();
    for (int v : tri) f(5 * v) += q * area / 3.0;
  }
  std::vector<linalg::PrescribedDof> fixed;
  int centre = -1;
  for (int i = 0; i < n; ++i) {
    fixed.push_back({5 * i + 1, 0.0});
    fixed.push_back({5 * i + 2, 0.0});
    if (on_edge(m.nodes[i], side, side)) fixed.push_back({5 * i, 0.0});
    if ((m.nodes[i] - Eigen::Vector3d(0.5, 0.5, 0)).norm() < 1e-9) centre = i;
  }
  REQUIRE(centre >= 0);
  const linalg::StaticSolution s = linalg::solve_static(K, f, fixed);
  const double D = E * t * t * t / (12 * (1 - nu * nu));
  CHECK(s.displacements(5 * centre) == Approx(0.00406 * q * std::pow(side, 4) / D).epsilon(0.01));  // Timoshenko
}

TEST_CASE("CHOLMOD solve: a mechanism is reported, not solved", "[fem][solver]") {
  const meshes::SurfaceMesh m = rectangle(2, 2, 1.0, 1.0, 0.0);
  const linalg::SparseMatrix K = fem::assemble_membrane_stiffness(m, {1e6, 0.3, 1e-3}, fem::global_frames(9));
  REQUIRE_THROWS_WITH(linalg::solve_static(K, Eigen::VectorXd::Ones(27), {}), Catch::Contains("not positive definite"));
  REQUIRE_THROWS_AS(fem::validate(fem::MembraneMaterial{1e6, 0.51, 1e-3}), Error);
  REQUIRE_NOTHROW(fem::validate(fem::MembraneMaterial{1e6, 0.5, 1e-3}));
}
