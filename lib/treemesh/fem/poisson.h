#pragma once
/// @file poisson.h
/// The Poisson problem -Laplace(u) = f in the mesh's domain, u = g on its boundary, solved with
/// P1 or P2 Lagrange elements (lagrange_element.h, dof_map.h) and Eigen's preconditioned
/// conjugate gradients.
///
/// Method: assembly.h builds the SPD system K_II u_I = F_I - K_IB g_B over the interior dofs
/// (the Dirichlet dofs, on the boundary found from the cells (dof_map.h), take g at their
/// points); CG solves it from u_I = 0.
///
/// Tolerance: CG stops when ||K_II u_I - b||_2 <= tolerance * ||b||_2 (Eigen's relative
/// residual; default 1e-10, far below the discretisation error of any mesh we make), or after
/// max_iterations; `converged` says which.

#include <cstddef>
#include <functional>
#include <map>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

enum class Preconditioner {
  kIncompleteCholesky,  ///< Eigen::IncompleteCholesky (zero fill beyond the pattern, shifted)
  kDiagonal,            ///< Jacobi
};

struct PoissonParams {
  int order = 1;             ///< 1 (P1) or 2 (P2)
  double tolerance = 1e-10;  ///< relative residual of CG, in (0, 1)
  int max_iterations = 0;    ///< <= 0: 2 * #unknowns + 100
  Preconditioner preconditioner = Preconditioner::kIncompleteCholesky;
};

template <int Dim>
struct PoissonProblem {
  std::function<double(const Vec<Dim>&)> f;  ///< right-hand side
  std::function<double(const Vec<Dim>&)> g;  ///< Dirichlet data, evaluated at boundary dofs
  /// Optional: Dirichlet data on boundary groups only (dirichlet_groups.h), marker -> constant
  /// u, and the natural condition (zero normal flux) on the rest of the boundary; g is then
  /// not used (and may be empty).
  std::map<int, double> dirichlet_groups;
};

template <int Dim>
struct PoissonSolution {
  DofMap<Dim> dofs;
  std::vector<double> u;                  ///< #dofs nodal values (boundary dofs = g)
  std::map<int, std::size_t> group_dofs;  ///< with dirichlet_groups: marker -> its Dirichlet dofs
  std::size_t unknowns = 0;               ///< interior dofs (size of the CG system)
  std::size_t nonzeros = 0;               ///< nonzeros of K_II
  int iterations = 0;                     ///< CG iterations
  double residual = 0;                    ///< final relative residual
  bool converged = false;
  double assemble_s = 0, precondition_s = 0, solve_s = 0;  ///< wall times
};

/// Solves the problem on `m` (the mesh must pass check_fem_mesh).
/// @throws ParameterError for an order other than 1 or 2, a tolerance outside (0, 1) or a missing
/// f or g (g not with dirichlet_groups); InputError as check_fem_mesh and
/// restrict_dirichlet_to_groups. O(#C) assembly plus CG (about O(#dofs^(1 + 1/Dim))).
template <int Dim>
TREEMESH_API PoissonSolution<Dim> solve_poisson(const mesh::SimplexMesh<Dim>& m,
                                                const PoissonProblem<Dim>& problem,
                                                const PoissonParams& params = {});

}  // namespace treemesh::fem
