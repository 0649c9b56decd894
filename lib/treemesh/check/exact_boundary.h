#pragma once
/// @file exact_boundary.h
/// Validator of the exact-boundary contract (docs/mesh3d.md, "Exact boundaries") on a tet mesh
/// and its input surface, with tolerance `tol` (model units; the contract's is 1e-12 of the
/// bounding-box diagonal):
///   - every corner of `f` is a mesh vertex (within tol);
///   - every feature curve of `f` is a chain of mesh boundary edges: the mesh vertices on it
///     (within tol), in order along it, start at its first point and end at its last (a loop
///     has no ends: it closes, the last joined to the first), and each is joined to the next
///     by a boundary edge (a chord where it is curved);
///   - every boundary vertex lies on the input surface (within tol);
///   - every boundary triangle lies on its marker's group: its three vertices within tol of the
///     triangles with that tag (which must exist).
/// Independent of the code it checks: it reads only the mesh, the surface and its features.
/// O(B log T + total feature length / cell), B boundary triangles.

#include <cstddef>
#include <string>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {

struct ExactBoundaryReport {
  bool ok = true;
  std::size_t corners = 0, corners_missing = 0;
  std::size_t curves = 0, curves_broken = 0;
  std::size_t boundary_vertices = 0, vertices_off_surface = 0;
  std::size_t boundary_triangles = 0, triangles_off_group = 0;
  double max_surface_distance = 0;  ///< largest boundary vertex distance to the surface
  std::string first_problem;        ///< "" when ok
};

TREEMESH_API ExactBoundaryReport check_exact_boundary(const TetMesh& m, const TriangleSurface& s,
                                                      const SurfaceIndex& index,
                                                      const SurfaceFeatures& f, double tol);

}  // namespace treemesh::mesh
