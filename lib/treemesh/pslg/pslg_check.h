#pragma once
/// @file pslg_check.h
/// Validation of a planar straight-line graph before meshing: what Triangle would silently
/// repair or trip over (duplicate vertices, crossing segments, T-junctions, misplaced seeds) is
/// reported here, precisely, instead.

#include "treemesh/core/export.h"
#include "treemesh/geometry/pslg.h"

namespace treemesh::mesh {

/// Checks that `p` is a valid PSLG; returns normally when it is.
///
/// Defects, reported in this order (the first one found, and within a kind the one that appears
/// earliest in the file):
///
/// | defect                                               | message (FILE:LINE of the first)   |
/// |------------------------------------------------------|------------------------------------|
/// | no vertices                                          | the PSLG has no vertices           |
/// | a NaN or infinite vertex coordinate                  | vertex 3 has a non-finite ...      |
/// | a segment endpoint that is not a vertex              | segment 3 references vertex 12 ... |
/// | a zero-length segment (same index or same point)     | segment 4 has zero length ...      |
/// | two vertices at exactly the same point               | vertex 3 is duplicated by vertex 9 |
/// | two segments joining the same two vertices           | segment 2 is duplicated by ...     |
/// | two segments overlapping along a piece of line       | segment 3 overlaps segment 9 ...   |
/// | two segments crossing at a point interior to both    | segment 4 crosses segment 9 ...    |
/// | a vertex in the interior of a segment (T-junction)   | vertex 7 lies on segment 3 ...     |
/// | a hole or region seed NaN, outside the vertices'     | hole 2 at (x, y) lies outside ...  |
/// |   bounding box, or exactly on a segment              | region 1 at (x, y) lies on ...     |
///
/// Segments sharing an endpoint are fine unless they overlap. Free vertices (on no segment) and
/// dangling or open chains are legal. Elements are named by their file number
/// (index + p.first_index) when p.source is set, from 1 otherwise; a second element's source line
/// follows it in parentheses: "FILE:17: segment 4 crosses segment 9 (line 22) at (0.5, 0.25)".
///
/// Touching versus crossing is decided exactly (CGAL's filtered exact orientation predicate on
/// the double coordinates); reported intersection points are rounded.
/// @throws InputError naming the defect as above.
/// Complexity: O(V log V + S log S + K) with K the segment pairs and vertex-segment pairs that
/// share a cell of a uniform grid of about S cells; linear-ish for well-spread input,
/// quadratic only when many segments crowd one cell (e.g. a vertex of huge degree).
TREEMESH_API void check_pslg(const Pslg& p);

}  // namespace treemesh::mesh
