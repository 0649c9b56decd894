#pragma once
/// @file conformity.h
/// Public validators of a simplex mesh's conformity (the invariants of simplex_mesh.h), written
/// independently of the meshers so that tests mean something. Geometric decisions are exact
/// (CGAL's Exact_predicates_inexact_constructions_kernel); floating-point coordinates are taken
/// as the exact values they are.
///
/// Checks, in this order; the first violation is reported, naming the cells, vertices and
/// coordinates involved:
///
///  1. array sizes: #cell_region == #cells, #boundary_marker == #boundary;
///  2. every vertex coordinate is finite;
///  3. every cell's vertex indices exist and are distinct;
///  4. every cell is positively oriented with nonzero area / volume (orientation_2 / _3):
///     triangles counter-clockwise, tetrahedra with det[b - a, c - a, d - a] > 0;
///  5. every facet (2D: edge, 3D: triangle) is shared by at most two cells, and two cells that
///     share it use it in opposite orientations;
///  6. no two used vertices have the same coordinates;
///  7. no used vertex lies in the relative interior of an edge (2D and 3D) or of a face (3D) of
///     the mesh: hanging nodes / T-junctions. In 3D, when the boundary surface (faces of exactly
///     one tetrahedron) is closed, consistently oriented (check 8) and embedded (two boundary
///     faces meet only in the vertices and the edge they share; exact, on the boundary faces
///     alone), and its edge-connected components are one, or nested only as cavities in bodies
///     (below), no vertex can hang and the search below is skipped: with checks 4-5 passed, the
///     number of tetrahedra covering a point is the winding number of the boundary surface
///     around it (interior faces cancel in pairs), the sum of its components' winding numbers.
///     One such component keeps its own at 0 or +-1 (+1 inside a body, whose faces point out of
///     the region they enclose; -1 inside a cavity). Components meet at most in vertices, so
///     component j's winding number N[i][j] is the same all over component i; with S_i the sum
///     over j != i, the count is S_i and S_i + 1 on the two sides of a body i, S_i - 1 and S_i
///     on those of a cavity i, and every bounded region of the complement has a component on
///     its border. The count is 0 or 1 everywhere exactly when S_i <= 0 for every body and
///     S_i <= 1 for every cavity. N[i][j] is 0 unless i's bounding box lies in j's (else one
///     exact ray cast from a vertex of i that j does not use; a ray through an edge or vertex
///     is replaced), and whether i is a body or a cavity is the sign of its signed volume
///     (needed only when S_i = 1; with a rounding-error bound, undecided: the search). At most
///     4096 components and 64 pairs of boxes in one another. With the count 0 or 1, a vertex
///     inside an interior face or edge, or an interior vertex inside any face or edge, would then
///     cover some points twice (the cells around that face or edge, or around that vertex, cover
///     a whole neighbourhood), and a boundary vertex inside a boundary face or edge makes two
///     boundary faces meet outside what they share. In 2D the same argument runs on the boundary
///     edges (edges of exactly one triangle): when every boundary vertex starts one and ends one
///     (disjoint closed polygons), two of them meet only in the endpoint they share (exact), and
///     the polygons are nested only as holes in bodies (the same S_i rule; N[i][j] by an exact
///     crossing count from a vertex of i, body or hole by the exact turn at a lowest vertex), the
///     search is skipped. Otherwise the candidates are the
///     vertices in each edge's or face's bounding box, found by CGAL's box_intersection_d
///     (O(n log^Dim n + k), graded or not, instead of #facets x #V); the reported violation is
///     the same either way;
///  8. 3D only: the boundary surface (faces of exactly one tetrahedron) is closed and consistently
///     oriented: every edge of it is used by exactly two boundary faces, in opposite directions
///     (fails at non-manifold edges, where tetrahedra meet along an edge only);
///  9. every vertex is used by a cell (unless `allow_unreferenced_vertices`);
/// 10. every facet in `boundary` has valid, distinct indices, is listed once, and is a facet of
///     the mesh; when it belongs to exactly one cell it has that cell's orientation (2D: the
///     domain on its left; 3D: the outward normal by the right-hand rule); when it belongs to two
///     it is an interior constraint (an error unless `allow_interior_facets`);
/// 11. when `boundary` is not empty (and `require_complete_boundary`), every facet of exactly
///     one cell is listed in it.
///
/// Tetrahedron faces, with outward orientation for a positive tetrahedron (a, b, c, d) =
/// (v0, v1, v2, v3), numbered by the opposite vertex:
///
///   face 0: (v1, v2, v3)   face 1: (v0, v3, v2)   face 2: (v0, v1, v3)   face 3: (v0, v2, v1)
///
/// Not checked: vertices inside a cell's interior, and overlaps of cells that share no facet.
///
/// Complexity: O(F) for the facet table (F = (Dim + 1) #C; a counting sort by the smallest vertex,
/// 12 bytes a facet in 3D), O(B log B + K) for the boundary (B boundary faces or edges, K pairs
/// of touching boxes), and the box search of check 7 only when the boundary cannot rule
/// hanging vertices out. At most 2^31 - 1 cells (more is reported as a violation).

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/tree/validate.h"

namespace treemesh::mesh {

/// A validator's verdict (shared with the tree validators): ok, or the first violation in words.
using tree::Validation;

/// What `is_conforming` tolerates.
struct ConformityParams {
  /// Vertices used by no cell are allowed (default: they are a violation, check 9).
  bool allow_unreferenced_vertices = false;
  /// Facets in `boundary` that two cells share (interior constraints, simplex_mesh.h) are
  /// allowed (default true).
  bool allow_interior_facets = true;
  /// When `boundary` is not empty, every boundary facet of the mesh must be listed in it
  /// (default true; an empty `boundary`, as read from a foreign file, is never incomplete).
  bool require_complete_boundary = true;
};

/// Checks the conformity of a triangle mesh (checks 1-7 and 9-11 above).
TREEMESH_API Validation is_conforming(const SimplexMesh<2>& m, const ConformityParams& params = {});

/// Checks the conformity of a tetrahedral mesh (checks 1-11 above).
TREEMESH_API Validation is_conforming(const SimplexMesh<3>& m, const ConformityParams& params = {});

}  // namespace treemesh::mesh
