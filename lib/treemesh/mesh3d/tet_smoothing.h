#pragma once
/// @file tet_smoothing.h
/// Optional optimisation pass for tetrahedral meshes: vertex positions are moved, one vertex at
/// a time, to raise the smallest dihedral angle of the tets around it. Connectivity, regions,
/// boundary triangles and markers are not touched; only `vertices` change.
///
/// Guarantees (each accepted move is checked on every tet around the moved vertex):
///  - the smallest dihedral angle of the mesh never decreases: in the min phase a move is kept
///    only when the smallest dihedral over the vertex's tets strictly rises (by more than 1e-9
///    degrees), so every tet it changes ends above the old local minimum, which is >= the
///    global one; in the max phase no changed tet may go below the minimum the min phase reached
///    (or, with `max_phase_min_angle`, below max(that value, the minimum at the start));
///  - no tet inverts (every changed tet keeps a positive volume, and its angles are above the
///    old minimum, so it is far from degenerate);
///  - with `keep_max_dihedral` the largest dihedral angle never exceeds the input's: no changed
///    tet may have an angle above the mesh's largest dihedral angle at the start; the max
///    phase only keeps moves that strictly lower the largest angle around the vertex;
///  - boundary vertices (on a face of exactly one tet) that lie on the input surface stay on it:
///    every candidate position is projected to its closest point on the surface (nearest
///    triangle by the SurfaceIndex, closest point on that triangle), and the boundary triangles
///    around the vertex may turn by at most `max_normal_turn` from their normals at the start.
///    Boundary vertices not on the surface (faces a manifold repair exposed) and vertices of
///    listed interior facets (`m.boundary` faces shared by two tets) do not move.
///
/// Method, per pass: the vertices whose incident smallest dihedral is below `target_angle` are
/// visited worst first; each tries the centroid of its neighbours (boundary: of its boundary
/// neighbours, projected), then up to `steps` steps of min-dihedral ascent: the gradients of the
/// near-smallest angles (finite differences; boundary: in the surface's tangent plane), the
/// steepest ascent direction of their minimum (the shortest vector in their convex hull), a step
/// to where the linear model meets the next angle, halved until the local minimum rises.
/// Then (`reduce_max`) a second phase does the same for 180 minus the largest angle, visiting
/// the vertices whose largest incident angle exceeds `max_target_angle`, worst first, with no
/// angle allowed below the minimum the first phase reached (or the `max_phase_min_angle`).
/// Cost: O(#C) per pass plus the visited vertices' stars; one surface query per boundary
/// candidate position.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {

struct TetSmoothParams {
  /// Passes over the vertices (a pass that moves nothing ends the smoothing). >= 0. Each pass
  /// visits only the vertices still below `target_angle`, so later passes are cheap.
  int passes = 8;
  /// Vertices whose smallest incident dihedral angle is at least this (degrees) are not visited.
  /// 180 visits every vertex; lower is faster. In (0, 180].
  double target_angle = 35;
  /// Ascent steps per vertex visit, after the centroid candidate. >= 0.
  int steps = 4;
  /// Move boundary vertices along the input surface (needs a surface). false: they stay.
  bool move_boundary = true;
  /// Never let a dihedral angle exceed the mesh's largest one at the start.
  bool keep_max_dihedral = true;
  /// After raising the minimum, a second phase (up to `passes` passes) lowers the largest
  /// angles the same way (objective 180 minus the largest incident angle), never letting an
  /// angle fall below the minimum the first phase reached.
  bool reduce_max = true;
  /// Max phase: vertices whose largest incident dihedral angle is at most this are not visited.
  /// In [0, 180).
  double max_target_angle = 135;
  /// Max phase: no tet's smallest angle falls below min(this, its smallest angle before the
  /// move) either (degrees, in [0, 60); 0: off): with a target such as 18, lowering the largest
  /// angles never makes a new tet below 18 nor a tet already below it worse, where otherwise
  /// any tet may fall to the minimum the first phase reached (a few pinned poor tets' angle).
  double max_phase_floor = 0;
  /// Max phase: the smallest angle it may trade down to, in degrees, in [0, 60); 0 (the
  /// default): none, every tet stays above the minimum the min phase reached. With a value T
  /// the max phase may lower that minimum to max(T, the mesh's minimum at the start), so the
  /// tets whose smallest and largest angles are both pinned can give some of the one for the
  /// other. (--smooth uses T = 25: the torus goes from [33.92, 138.89] to [28.81, 120.00].)
  double max_phase_min_angle = 0;
  /// Largest turn (degrees) of a boundary triangle's normal from its normal at the start, in
  /// [0, 180]: keeps the boundary close to the surface between its vertices.
  double max_normal_turn = 20;
  /// Vertex ids that must not move (e.g. input points kept as mesh vertices). Ids >= #V are a
  /// ParameterError.
  std::vector<std::uint32_t> fixed;
  /// Optional: where boundary vertex v may go instead of the input surface: the allowed point
  /// nearest to x, with the unit normal of the surface there in *normal (the tangent plane of
  /// the ascent). Set, it replaces the projection onto `surface` (which may then be null) and
  /// a boundary vertex is movable when it lies where the hook puts it. The exact-boundary mode
  /// passes one that keeps curve vertices on their curves and face vertices on their groups
  /// (feature_match.h: FeatureConstraints).
  std::function<Vec<3>(std::uint32_t v, const Vec<3>& x, Vec<3>* normal)> boundary_projection;
  /// Dihedral extremes (degrees) of tets that belong with the given ones but are not given: a
  /// part cut out of a larger mesh (sub_mesh.h), whose other tets the run never changes. They
  /// count in the ranges before and after (TetSmoothStats) and in the max phase's floor, as if
  /// they were given. Default: none.
  double outside_min_dihedral = std::numeric_limits<double>::infinity();
  double outside_max_dihedral = -std::numeric_limits<double>::infinity();
  /// With boundary_projection: the bounding box of those tets' vertices (lo > hi: none). The
  /// box of all vertices sets the scale of "on the surface" (1e-9 of its diagonal).
  Box<3> outside_box{
      {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
       std::numeric_limits<double>::infinity()},
      {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
       -std::numeric_limits<double>::infinity()}};
  ProgressFn progress;  ///< stage "smooth" ("smooth max"): done / total visits of the current pass
};

struct TetSmoothStats {
  double min_dihedral_before = 0, min_dihedral_after = 0;  ///< degrees, over all tets
  double max_dihedral_before = 0, max_dihedral_after = 0;  ///< degrees
  std::size_t visited = 0;                                 ///< vertex visits, all passes
  std::size_t moves =
      0;  ///< accepted visits of the min phase (a vertex may move in several passes)
  std::size_t max_moves = 0;         ///< accepted visits of the max phase
  std::size_t moved = 0;             ///< distinct vertices that moved
  std::size_t boundary_moved = 0;    ///< of those, boundary vertices (moved along the surface)
  std::size_t surface_vertices = 0;  ///< boundary vertices on the surface (movable)
  std::size_t fixed_vertices = 0;    ///< vertices that were not allowed to move
  std::size_t passes_run = 0;        ///< passes of the min phase
  std::size_t max_passes_run = 0;    ///< passes of the max phase
  double max_surface_distance = 0;   ///< largest distance of a moved boundary vertex to the surface
  double seconds = 0;
};

/// Smooths `m` in place (see the file comment). `surface` (with its `index`; when `index` is
/// null one is built) lets boundary vertices move along the surface; null keeps them fixed.
/// Precondition: every tet positively oriented (as every mesher's output).
/// @throws InputError when a cell names a missing vertex or is not positively oriented;
/// ParameterError for parameters out of range.
/// The smallest and largest dihedral angle (degrees) of m's tets other than those listed in
/// `skip` (ascending tet indices), computed as smooth_tets computes them (so the same to the
/// last bit): TetSmoothParams::outside_min_dihedral / outside_max_dihedral for a part cut out of
/// m (sub_mesh.h). {+inf, -inf} when no tet is left; a tet that is not positive is skipped.
TREEMESH_API std::pair<double, double> dihedral_range_without(
    const TetMesh& m, const std::vector<std::uint32_t>& skip);

TREEMESH_API void smooth_tets(TetMesh& m, const TriangleSurface* surface, const SurfaceIndex* index,
                              const TetSmoothParams& params = {}, TetSmoothStats* stats = nullptr);

}  // namespace treemesh::mesh
