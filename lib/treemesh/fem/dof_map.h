#pragma once
/// @file dof_map.h
/// The degrees of freedom of a P1 or P2 Lagrange space on a simplex mesh: their positions, the
/// global dofs of every cell in local order (lagrange_element.h), and which dofs lie on the
/// boundary (where Dirichlet data is imposed). For P2 the dof points with the cells are the
/// 6-node triangle / 10-node tetrahedron mesh (VTK types 22 / 24).
///
/// Numbering: dof v < #V is vertex v (same index as the mesh); the edge dofs follow, edge e
/// of the mesh (edges in lexicographic order of their sorted vertex pairs) being dof #V + e, at
/// the edge's midpoint (straight-sided elements).
///
/// The boundary is found from the cells, not from `SimplexMesh::boundary` (which may also hold
/// interior constrained facets, or be absent in a foreign file): a facet is on the boundary when
/// exactly one cell has it. A dof is on the boundary when it is a vertex (or the midpoint of an
/// edge) of a boundary facet.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

template <int Dim>
struct DofMap {
  int order = 1;                         ///< 1 or 2
  int per_cell = Dim + 1;                ///< local_dof_count<Dim>(order)
  std::vector<Vec<Dim>> points;          ///< #dofs positions
  std::vector<std::uint32_t> cell_dofs;  ///< #C * per_cell, cell c's dofs at [c * per_cell, ...)
  std::vector<char> on_boundary;         ///< #dofs, 1 when on the boundary
  std::size_t size() const { return points.size(); }
};

/// Checks that `m` can carry a finite-element space: at least one cell, every cell names
/// existing vertices, every vertex finite and used by some cell, every cell positively oriented
/// with nonzero measure (floating-point determinant).
/// @throws InputError with a message naming the first offending cell or vertex, e.g.
/// "cell 12 (vertices 3 7 9 4) is inverted (signed volume -0.0013)". O(#V + #C).
template <int Dim>
TREEMESH_API void check_fem_mesh(const mesh::SimplexMesh<Dim>& m);

/// The dofs of the order-`order` Lagrange space on `m` (check_fem_mesh first).
/// @throws ParameterError unless order is 1 or 2; InputError as check_fem_mesh.
/// O(#C log #C).
template <int Dim>
TREEMESH_API DofMap<Dim> make_dof_map(const mesh::SimplexMesh<Dim>& m, int order);

}  // namespace treemesh::fem
