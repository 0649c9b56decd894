#pragma once
/// @file stiffness_condition.h
/// Estimates of the spectral condition number of the P1 stiffness matrix K_II (Dirichlet dofs
/// eliminated, assembly.h), plain and Jacobi-scaled (D^-1/2 K_II D^-1/2, D = diag K_II: the
/// number CG with a diagonal preconditioner sees, which removes the pure size grading and keeps
/// the part due to element shape).
///
/// lambda_max by power iteration (the Rayleigh quotient, a lower bound that increases),
/// lambda_min by inverse iteration with a sparse Cholesky factor (an upper bound); both stop when
/// the estimate changes by less than `rel_change` over an iteration. The condition estimate
/// lambda_max / lambda_min is therefore from below, converging.

#include <cstddef>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

struct ConditionParams {
  int max_iterations = 3000;   ///< per eigenvalue
  double rel_change = 1e-7;    ///< stop when |new - old| <= rel_change * new
};

struct StiffnessCondition {
  std::size_t unknowns = 0;
  double lambda_min = 0, lambda_max = 0, condition = 0;                      ///< K_II
  double scaled_lambda_min = 0, scaled_lambda_max = 0, scaled_condition = 0;  ///< D^-1/2 K D^-1/2
  int iterations = 0;          ///< all the power and inverse iterations
};

/// The estimates for the P1 stiffness matrix of `m`. @throws InputError as check_fem_mesh (and
/// when the mesh has no interior vertex). O(#iterations nnz) plus the factorisation.
template <int Dim>
TREEMESH_API StiffnessCondition stiffness_condition(const mesh::SimplexMesh<Dim>& m,
                                                    const ConditionParams& params = {});

}  // namespace treemesh::fem
