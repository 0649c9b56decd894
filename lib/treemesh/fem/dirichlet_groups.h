#pragma once
/// @file dirichlet_groups.h
/// Dirichlet data per boundary group (docs/fem.md, "Boundary groups"): u = a constant on the
/// facets of chosen boundary markers, the natural condition (zero normal flux) on the rest of
/// the boundary. The groups are the mesh's own boundary facets (SimplexMesh::boundary with
/// boundary_marker; names in marker_names), e.g. the physical groups of a `.msh`.
///
/// A dof is Dirichlet when it is a vertex (or, for P2, an edge midpoint) of a facet whose marker
/// has a value. Where two such groups meet, their values must agree at the shared dofs.

#include <cstddef>
#include <map>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

struct GroupDirichlet {
  std::vector<double> value;        ///< #dofs: u at the Dirichlet dofs, 0 elsewhere
  std::map<int, std::size_t> dofs;  ///< marker -> its Dirichlet dofs (shared ones counted in each)
};

/// Makes the dofs on the facets of the markers in `value_by_marker` the Dirichlet dofs of `d`
/// (d.on_boundary, which make_dof_map set for the whole boundary, is replaced) and returns
/// their values. @throws InputError when `m` has no boundary facets, a marker has no facet, or
/// two groups with different values share a
/// dof (naming the groups and the point); ParameterError for an empty map or a non-finite value.
/// O(#C log #C + #B).
template <int Dim>
TREEMESH_API GroupDirichlet restrict_dirichlet_to_groups(
    const mesh::SimplexMesh<Dim>& m, DofMap<Dim>& d, const std::map<int, double>& value_by_marker);

}  // namespace treemesh::fem
