#pragma once
/// @file surface_check.h
/// Validation of a triangle surface before 3D meshing: the surface must bound a volume, i.e. be
/// closed, edge-manifold, consistently oriented within each connected piece and free of
/// self-intersections. Every defect is reported precisely (which triangle, which vertices,
/// where) instead of surfacing later as a wrong inside test or a failed mesh.

#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/geometry/surface_edges.h"

namespace treemesh::mesh {

/// Checks that `s` is a closed surface that bounds a volume; returns normally when it is.
///
/// Defects, reported in this order (the first kind found; within a kind the earliest, by
/// triangle index then by edge (v0 v1, v1 v2, v2 v0) within the triangle, or by the smaller
/// vertex index for duplicate vertices, or by the smaller pair (i, j) of triangles):
///
/// | defect                                                | message starts (after "FILE: ")    |
/// |-------------------------------------------------------|------------------------------------|
/// | no triangles                                          | the surface has no triangles       |
/// | a triangle index that names no vertex                 | triangle 4 = (...) references ...  |
/// | a NaN or infinite coordinate of a used vertex         | vertex 7 has a non-finite ...      |
/// | a degenerate triangle: a repeated vertex index, or    | degenerate triangle 5 = (3, 3, 7)  |
/// |   zero area (corners collinear, exact predicate)      |   ... / ... has zero area ...      |
/// | two used vertices at the same point (suggests welding)| duplicate vertices 3 and 9 at ...  |
/// | an edge with one triangle only                        | edge (i, j) belongs to one         |
/// |                                                       |   triangle only: ... has a hole    |
/// | an edge with more than two triangles                  | non-manifold edge (i, j) ...       |
/// | an edge traversed twice in the same direction         | inconsistent orientation: ...      |
/// | two triangles that intersect other than along their   | self-intersection: triangles i     |
/// |   shared edge or vertex (touching counts)             |   = (...) and j = (...) intersect  |
///
/// Triangles and vertices are named by their index in `s` (0-based; for a file read by
/// io::read_surface, vertex k is the file's k-th vertex counting from 0, also for OBJ, and a
/// polygon's triangles follow each other); the messages give the coordinates too.
///
/// Not defects:
/// - unreferenced vertices (they are ignored);
/// - the orientation of a component as a whole: a component oriented inward, or nested shells
///   oriented either way, are fine (the mesher's inside test does not depend on orientation);
/// - several components (each is checked on its own; components that intersect each other
///   are reported as a self-intersection);
/// - a vertex where two sheets touch (a "pinched" vertex, e.g. two tetrahedra sharing only a
///   vertex): the enclosed volume is still well defined.
///
/// Exactness: zero area, coplanarity and intersections are decided by CGAL's filtered exact
/// predicates on the double coordinates. Candidate triangle pairs come from CGAL's
/// box_intersection_d on the triangles' bounding boxes. Triangles sharing an edge intersect only
/// when they are coplanar and fold onto each other; triangles sharing a vertex intersect when
/// the edge opposite that vertex in one of them meets the other; triangles sharing no vertex
/// intersect when they meet at all.
/// @throws InputError naming the defect as above.
/// Complexity: O(T log T + K) with K the pairs of triangles whose bounding boxes meet (about
/// 15 T for a typical surface mesh).
TREEMESH_API void check_closed_surface(const TriangleSurface& s);

}  // namespace treemesh::mesh
