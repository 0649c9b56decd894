#pragma once
/// @file tet_boundary.h
/// The boundary faces of a tet mesh: faces of exactly one tet; and the face table behind it.

#include <cstdint>
#include <functional>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

/// Faces of exactly one tet, oriented outward (face k of (a, b, c, d) opposite vertex k, as in
/// conformity.h), marker 0, in sorted-key order. Replaces m.boundary and m.boundary_marker.
/// O(#C log d) for vertex degree d; about 16 bytes per tet of scratch.
TREEMESH_API void compute_tet_boundary(TetMesh& m);

/// The same, for a caller that knows a face interior when all three of its vertices are flagged
/// in `inner` (#V entries): such faces are not looked at (the stuffing's inside vertices).
TREEMESH_API void compute_tet_boundary(TetMesh& m, const std::vector<char>* inner);

/// Visits every distinct face of the tets of m once, in ascending order of its sorted vertex
/// triple: f(uses, n) gets the n >= 1 uses of the face as 4 * tet + k (face k of the tet,
/// opposite its vertex k), ascending. Faces are bucketed by their smallest vertex (a counting
/// sort) and sorted within a bucket, so the scratch is 4 bytes per face plus 4 per vertex.
/// With `skip` (an entry for every vertex id used), faces whose three vertices are all flagged
/// are left out. Precondition: #C < 2^30.
TREEMESH_API void for_each_tet_face(
    const TetMesh& m, const std::function<void(const std::uint32_t* uses, std::size_t n)>& f,
    const std::vector<char>* skip = nullptr);

/// The vertices of face k of cell c, outward for a positive tet (face 0: (v1, v2, v3), 1:
/// (v0, v3, v2), 2: (v0, v1, v3), 3: (v0, v2, v1)).
inline std::array<std::uint32_t, 3> tet_face(const TetMesh::Cell& c, int k) {
  switch (k) {
    case 0: return {c[1], c[2], c[3]};
    case 1: return {c[0], c[3], c[2]};
    case 2: return {c[0], c[1], c[3]};
    default: return {c[0], c[2], c[1]};
  }
}

}  // namespace treemesh::mesh
