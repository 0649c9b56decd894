#pragma once
/// @file surface_distance.h
/// Boundary fidelity: the two-sided Hausdorff distance between a mesh's boundary triangles and
/// the input surface, sampled.
///
/// Each side is sampled at its vertices (once each) and triangle centroids (for `refine` > 0
/// instead of the centroids the points of a barycentric grid with refine + 2 points per edge,
/// corners excluded); each sample's
/// exact distance to the other surface (a CGAL AABB tree of its triangles) is taken, and the
/// maximum over the samples is the one-sided distance. Sampled maxima are lower bounds of the
/// true one-sided Hausdorff distances; the gap is at most the largest sample spacing times the
/// surfaces' curvature, far below a cell for our meshes. O((n + m) log(n + m)).

#include <cstddef>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::mesh {

struct SurfaceDistance {
  double mesh_to_input = 0;  ///< max over mesh-boundary samples of the distance to the input
  double input_to_mesh = 0;  ///< max over input samples of the distance to the mesh boundary
  double mean_mesh_to_input = 0;
  std::size_t samples = 0;
  double hausdorff() const { return mesh_to_input > input_to_mesh ? mesh_to_input : input_to_mesh; }
};

/// Distances between the boundary triangles of `m` (m.boundary) and the surface `s`.
/// @throws InputError if either has no triangles.
TREEMESH_API SurfaceDistance boundary_distance(const TetMesh& m, const TriangleSurface& s,
                                               int refine = 0);

}  // namespace treemesh::mesh
