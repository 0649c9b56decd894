#pragma once
/// @file sub_mesh.h
/// A part of a tet mesh cut out to be optimised on its own and put back (docs/mesh3d.md,
/// "Exact boundaries"): the exact mode's band optimisation and its optimisation around released
/// features move only a few vertices of a large mesh, so they run on the tets around those
/// vertices instead of the whole mesh, whose other tets they never change.
///
/// The part: every tet with a flagged vertex (after `rings` rings of tets around the flagged
/// vertices), and the boundary triangles with such a vertex. Its vertices are numbered in the
/// mesh's order and its tets and triangles keep the mesh's order, so a run on the part visits
/// vertices and tets in the order a run on the whole mesh would (ties by index included).
///
/// put_back writes the part's vertex positions, tets and boundary triangles back in the order a
/// run on the whole mesh leaves them in: flips (tet_flips.h) keep the tets they do not replace
/// in order and append the tets they make, and replace boundary triangles in place. So when the
/// run never reaches a tet outside the part (it moves and flips only around flagged vertices
/// whose tets are all in the part), the result is the whole-mesh run's, byte for byte.

#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

struct SubMesh {
  TetMesh mesh;                       ///< the part, in its own numbering
  std::vector<std::uint32_t> global;  ///< the part's vertex -> the mesh's, ascending
  std::vector<std::uint32_t> cells;   ///< the part's tet -> the mesh's, ascending
  std::vector<std::uint32_t> faces;   ///< the part's boundary triangle -> the mesh's, ascending
  /// The bounding box of the mesh's vertices left out (lo > hi when none).
  Box<3> outside_box;
  /// The flags grown by the rings, one per mesh vertex.
  std::vector<char> grown;
  /// Per vertex of the part: every tet of the mesh around it is in the part.
  std::vector<char> complete;
  /// The part's vertex of mesh vertex v, or kOut.
  static constexpr std::uint32_t kOut = 0xffffffffu;
  std::vector<std::uint32_t> local;
};

/// The part of m around the vertices flagged in `flags` (one per vertex of m) grown by `rings`
/// rings of tets (>= 0). ParameterError for flags of the wrong size or rings < 0.
TREEMESH_API SubMesh cut_out(const TetMesh& m, const std::vector<char>& flags, int rings);

/// The part's positions, tets and boundary triangles into m (which must not have changed since
/// cut_out). The part may have other tets than it had (flips), but as many boundary triangles:
/// else an Error (a bug).
TREEMESH_API void put_back(TetMesh& m, const SubMesh& part);

}  // namespace treemesh::mesh
