// Mesh and solve Poisson with the FEM module: the unit square meshed by the 2D mesher at two
// sizes, -Laplace(u) = f with the manufactured solution u = sin(pi x) sin(pi y) as Dirichlet
// data, P1 elements, Eigen's preconditioned CG; the L2 error falls with the mesh size at the
// rate P1 promises (2). Exit 0 when both solves converge and the measured rate is above 1.8.
//   poisson
#include <treemesh/fem/error_norms.h>
#include <treemesh/fem/manufactured.h>
#include <treemesh/fem/poisson.h>
#include <treemesh/mesh2d/mesh2d.h>

#include <cmath>
#include <cstdio>

int main() {
  namespace fem = treemesh::fem;
  namespace mesh = treemesh::mesh;
  mesh::Pslg square;
  square.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  square.segments = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  square.segment_markers = {1, 1, 1, 1};
  const auto problem = fem::manufactured_problem<2>("sine");
  double h[2] = {1.0 / 16, 1.0 / 32}, l2[2] = {0, 0};
  bool converged = true;
  for (int k = 0; k < 2; ++k) {
    const mesh::TriMesh m = mesh::mesh_pslg(square, {.max_size = h[k]});
    const auto s = fem::solve_poisson<2>(m, {problem.f, problem.u});
    const auto e = fem::error_norms<2>(m, s.dofs, s.u, problem.u, problem.grad_u);
    l2[k] = e.l2;
    converged = converged && s.converged;
    std::printf("h %.5f: %zu triangles, %zu unknowns, %d CG iterations, L2 error %.3e, H1 %.3e\n",
                h[k], m.cells.size(), s.unknowns, s.iterations, e.l2, e.h1_semi);
  }
  const double rate = std::log(l2[0] / l2[1]) / std::log(h[0] / h[1]);
  std::printf("L2 rate %.2f (P1: 2)\n", rate);
  return converged && rate > 1.8 ? 0 : 1;
}
