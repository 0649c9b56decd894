#pragma once
/// @file quadratic_mesh_writer.h
/// Second-order meshes (6-node triangles, 10-node tetrahedra) from the P2 dof map of a simplex
/// mesh (fem/dof_map.h: vertices, then one node per edge at its midpoint; straight-sided), in
/// the format of the extension:
///
/// | extension | format                 | cells                                                  |
/// |-----------|------------------------|--------------------------------------------------------|
/// | .vtu      | VTK XML (solution_writer.h, no fields) | VTK_QUADRATIC_TRIANGLE 22 / VTK_QUADRATIC_TETRA 24 |
/// | .msh      | Gmsh MSH 4.1 ASCII     | element type 9 (triangle6) / 11 (tetrahedron10)        |
/// | .node/.ele| Triangle / TetGen -o2  | 6 nodes per triangle / 10 per tetrahedron              |
///
/// Node order per cell (local numbers of fem/lagrange_element.h: vertices v0..vDim, then the
/// edges (0,1) (1,2) (2,0) [(0,3) (1,3) (2,3)]):
///
///   VTK 22 / Gmsh 9      v0 v1 v2 e01 e12 e20
///   VTK 24               v0 v1 v2 v3 e01 e12 e20 e03 e13 e23
///   Gmsh 11              v0 v1 v2 v3 e01 e12 e20 e03 e23 e13   (the last two swapped)
///   Triangle -o2 .ele    v0 v1 v2 e12 e20 e01   (midpoints opposite corners 0, 1, 2)
///   TetGen -o2 .ele      v0 v1 v2 v3 e23 e03 e01 e12 e13 e02   (as tetgen 1.5 -o2 writes them)
///
/// .msh: one entity (dimension Dim, tag r + 1) and physical group r + 1 per cell region r (all
/// regions must be >= 0), nodes numbered from 1 in dof order, cells numbered from 1 in mesh
/// order; the boundary facets are not written. .node/.ele: numbered from 1, the region as the
/// one regional attribute. Coordinates as shortest round-trip decimals. All or nothing.

#include <string>

#include "treemesh/core/export.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::io {

/// Writes the order-2 `dofs` of `m` to `path` (table above).
/// @throws ParameterError for an unknown extension or dofs of order 1;
/// InputError for a negative region in .msh; IoError when a file cannot be written.
/// O(#dofs + #C).
template <int Dim>
TREEMESH_API void write_quadratic_mesh(const mesh::SimplexMesh<Dim>& m,
                                       const fem::DofMap<Dim>& dofs, const std::string& path);

}  // namespace treemesh::io
