#pragma once
/// @file respects_input.h
/// Does a triangle mesh respect its input PSLG? Independent of the mesher (it only looks at the
/// output and the input), so tests and the CLI can trust it:
///
///  1. every input vertex is a mesh vertex (the same coordinates, exactly);
///  2. every input segment a-b is a union of mesh edges: a chain of mesh edges from a to b whose
///     vertices lie on the segment, moving towards b. "On" allows kOnSegmentTolerance times the
///     segment's length off the line: Steiner points that split a segment are rounded
///     constructions (a midpoint of doubles is not exactly on a slanted line);
///
/// Input vertices and segments outside the meshed domain (in a hole, outside the outline) are
/// exempt with `ignore_outside`: an input vertex that is not a mesh vertex must then lie in no
/// mesh triangle (closed), and a segment with such an endpoint must have its midpoint in none.

#include "treemesh/core/export.h"
#include "treemesh/geometry/pslg.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/tree/validate.h"

namespace treemesh::mesh {

/// Distance from a segment's line, relative to its length, below which a mesh vertex counts as
/// on the segment: far below any mesh edge (the meshers' edges are > 1e-9 of the segment).
inline constexpr double kOnSegmentTolerance = 1e-11;

struct RespectsInputParams {
  /// Skip input vertices and segments outside the mesh (see above). Default true.
  bool ignore_outside = true;
};

/// Checks 1-2 above; the first violation is named (input element, coordinates).
/// Complexity: O(V log V + sum over segments of chain length x vertex degree), plus O(#C) for
/// each input element outside the mesh.
TREEMESH_API tree::Validation respects_input(const TriMesh& m, const Pslg& input,
                                             const RespectsInputParams& params = {});

}  // namespace treemesh::mesh
