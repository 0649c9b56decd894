#pragma once
/// @file tet_flips.h
/// Topological improvement of a tetrahedral mesh by 2-3 flips and edge removal (docs/mesh3d.md,
/// "Exact boundaries"): the exact mode's answer to the tets that smoothing cannot mend because
/// their vertices are pinned to corners, feature curves or faces.
///
///   2-3: two tets (a, b, c, d) and (a, b, c, e) sharing the interior face abc become three
///        around the new edge de, when de crosses the triangle abc;
///   edge removal (Shewchuk, "Two discrete optimization algorithms for the topological
///        improvement of tetrahedral meshes", 2002): the k tets (3 <= k <= 7) around an interior
///        edge ab with ring p0 .. p(k-1) become 2 (k - 2): a triangulation of the ring polygon,
///        chosen by dynamic programming to maximise the worst quality, coned to a and to b
///        (k = 3 is the 3-2 flip, k = 4 the 4-4 flip).
///
///   boundary edge removal (with boundary_flips): the same for a boundary edge ab whose two
///        boundary triangles are coplanar (unit normals equal to 1e-12; or within boundary_bend
///        degrees, where the domain changes by the sliver (a, b, p0, pk)) and of one marker, and
///        not both of whose ends are pinned: the open ring p0 .. pk of its k tets is
///        triangulated as the polygon closed by p0 pk, which becomes the new boundary edge; the
///        two new boundary triangles keep the marker and the plane (a 2-2 flip on the face).
///
/// A flip replaces tets by tets of the same union (but for a bent boundary edge removal's
/// sliver), so the vertices and the markers never change, and boundary triangles only by the
/// boundary edge removal; all else are interior faces and edges, and only between tets of one
/// region.
/// A flip is kept only when the worst quality of the new tets is strictly above the worst of
/// the old (quality q = min(min dihedral / min_target, (180 - max dihedral) / (180 - max_target)),
/// so q >= 1 means both targets met): the mesh's worst quality among the tets it touches never
/// falls, and no tet inverts (every new tet has a positive volume). Deterministic: bad tets are
/// visited worst first, ties by index; a tet changed in a pass waits for the next.
/// Cost per pass: O(#C log #C) for the face and edge tables of the active tets.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

struct TetFlipParams {
  double min_target = 18;   ///< degrees; tets below it (or above max_target) are visited
  double max_target = 150;  ///< degrees
  int passes = 6;           ///< a pass without a flip ends the loop; >= 0
  /// No flip makes a tet with a dihedral angle below min_floor or above max_cap (degrees), so
  /// with the mesh's own extremes the mesh's range never widens.
  double min_floor = 0, max_cap = 180;
  /// Optional (#V flags): only faces and edges with a vertex flagged here flip. Empty: all.
  std::vector<char> active;
  /// Remove boundary edges inside flat faces too (see above; boundary_bend for curved faces).
  bool boundary_flips = true;
  /// With boundary_flips: the two boundary triangles may bend by up to this many degrees
  /// (their normals' angle) instead of being coplanar. Such a flip changes the domain by the
  /// tet (a, b, p0, pk) (a sliver on the boundary: added where the edge is reflex, removed where
  /// it is convex); its four vertices are boundary vertices of one marker, so the new boundary
  /// triangles keep it. 0: flat faces only.
  double boundary_bend = 0;
  /// Optional (#V flags): a boundary edge between two pinned vertices (a feature curve's)
  /// is never removed.
  std::vector<char> pinned;
  /// Passes after the first visit only the bad tets with a vertex of a tet the previous pass
  /// made (the others would find no flip again); false visits every bad tet, for the tests:
  /// the flips are the same.
  bool focus_passes = true;
};

struct TetFlipStats {
  std::size_t flips23 = 0, edge_removals = 0;
  std::size_t boundary_edge_removals = 0;       ///< of the edge removals, on a boundary face
  std::size_t bent_boundary_edge_removals = 0;  ///< of those, across a bend (boundary_bend)
  int passes = 0;
  std::size_t bad_before = 0, bad_after = 0;  ///< active tets with q < 1
  double seconds = 0;
  /// Every vertex of a tet a flip made, ascending.
  std::vector<std::uint32_t> touched;
};

/// The tets with a vertex in params.active (all if empty) outside the targets (quality < 1).
TREEMESH_API std::size_t count_bad_tets(const TetMesh& m, const TetFlipParams& params);

/// Flips in place (cells and cell_region change, boundary triangles only by boundary edge
/// removal; vertices and markers do not). @throws ParameterError for targets outside
/// 0 < min_target < 60 < max_target < 180, passes < 0 or an `active` / `pinned` of the wrong
/// size.
TREEMESH_API void flip_tets(TetMesh& m, const TetFlipParams& params = {},
                            TetFlipStats* stats = nullptr);

}  // namespace treemesh::mesh
