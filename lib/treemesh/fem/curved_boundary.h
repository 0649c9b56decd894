#pragma once
/// @file curved_boundary.h
/// Second-order boundaries on the input surface: the midpoint nodes of boundary edges of a
/// 10-node tet mesh moved to the closest point of the surface the mesh approximates.
///
/// Each boundary edge dof (DofMap::on_boundary, not a vertex) goes to its closest point on the
/// surface (exact point-triangle distances, CGAL AABB tree). A curved tet must stay valid: the
/// Jacobian of its isoparametric map, relative to the straight tet, is checked at the 10 nodes
/// and the centroid; where its determinant falls below `min_jacobian` the boundary midpoints of
/// that tet go back to the straight edge midpoint, repeated until every tet passes (the straight
/// map has determinant 1 everywhere, so this ends). The vertices of the mesh are not moved: they
/// are on or within a cell of the surface already (stuffing's cut points and warped vertices).

#include <cstddef>

#include "treemesh/core/export.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::fem {

struct CurvedBoundaryStats {
  std::size_t boundary_midpoints = 0;  ///< boundary edge dofs
  std::size_t moved = 0;               ///< placed on the surface
  std::size_t kept_straight = 0;       ///< reverted to keep a tet valid
  double max_shift = 0;                ///< largest distance a midpoint moved
  double min_jacobian = 1;             ///< smallest relative Jacobian determinant sampled
};

/// Moves the boundary midpoints of the order-2 dofs `d` of `m` onto `s` (see above).
/// @throws ParameterError unless d.order == 2; InputError if s has no proper triangle.
TREEMESH_API CurvedBoundaryStats curve_boundary_onto(DofMap<3>& d, const mesh::TetMesh& m,
                                                     const mesh::TriangleSurface& s,
                                                     double min_jacobian = 0.2);

}  // namespace treemesh::fem
