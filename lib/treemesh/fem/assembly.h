#pragma once
/// @file assembly.h
/// Assembly of the Poisson system -Laplace(u) = f, u = g on the boundary, for P1 or P2 Lagrange
/// elements (lagrange_element.h) on the dofs of dof_map.h, with the Dirichlet dofs eliminated:
///
///   K_II u_I = F_I - K_IB g_B
///
/// over the interior dofs I (boundary dofs B set to g at their points). K is assembled cell by
/// cell from the exact element stiffness matrices, F with a rule of degree 2 order (quadrature.h:
/// f phi_i is integrated exactly for f of degree order, which keeps the optimal L2 and H1 rates).
/// The matrix is returned in compressed sparse form (no Eigen in the interface; K_II is
/// symmetric, so the rows are also its columns).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

/// K_II in compressed sparse row form, the reduced right-hand side, and the dof bookkeeping.
/// Indices are `int` (Eigen's default index type): up to 2^31 - 1 nonzeros.
struct SparseSystem {
  std::size_t unknowns = 0;       ///< #I
  std::vector<int> row_start;     ///< #I + 1 offsets into cols / values
  std::vector<int> cols;          ///< column (unknown) of each nonzero, sorted per row
  std::vector<double> values;     ///< the nonzeros
  std::vector<double> rhs;        ///< #I: F_I - K_IB g_B
  std::vector<int> unknown;       ///< #dofs: unknown number of the dof, -1 on the boundary
  std::vector<double> dirichlet;  ///< #dofs: g at boundary dofs, 0 elsewhere
};

/// Assembles the reduced system on `dofs` (made from `m`). f or g may be empty (taken as 0);
/// `g_values` (optional, #dofs) gives the Dirichlet value of every boundary dof instead of g.
/// @throws InputError when the system would exceed int indices. O(#C (n^2 + #rule n)).
template <int Dim>
TREEMESH_API SparseSystem assemble_poisson(const mesh::SimplexMesh<Dim>& m, const DofMap<Dim>& dofs,
                                           const std::function<double(const Vec<Dim>&)>& f,
                                           const std::function<double(const Vec<Dim>&)>& g,
                                           const std::vector<double>* g_values = nullptr);

}  // namespace treemesh::fem
