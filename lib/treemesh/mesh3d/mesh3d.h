#pragma once
/// @file mesh3d.h
/// The 3D mesher: closed triangle surface -> octree refined to its finest level in a band around
/// the surface, graded away from it as fast as the 2:1 balance allows -> face+edge balance ->
/// graded BCC lattice -> isosurface stuffing -> tetrahedral mesh (docs/mesh3d.md).
///
///   refine (band_refine.h): split a cell while its box, grown by 2 finest cell sides, meets the
///           surface (and the cell is above the finest level), while its side exceeds max_size or
///           the size function, or while it holds two or more refine_points
///   the root cube contains the surface's bounding box with at least 3 finest cells of margin
///   balance face+edge; lattice (bcc_lattice.h); stuffing (stuffing.h) with the inside test and
///   the exact segment crossings of surface_index.h
///
/// Why warping never touches a graded tet: a cell whose grown box misses the surface is at least
/// 2 finest sides away from it; its coarser tets lie inside it (and its same-size neighbour), so
/// no cut edge and no warped vertex belongs to them (docs/mesh3d.md).

#include <cstddef>
#include <functional>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/mesh3d/curve_chords.h"
#include "treemesh/mesh3d/feature_match.h"
#include "treemesh/mesh3d/feature_release.h"
#include "treemesh/mesh3d/manifold_repair.h"
#include "treemesh/mesh3d/mesh_limits.h"
#include "treemesh/mesh3d/tet_flips.h"
#include "treemesh/mesh3d/tet_smoothing.h"
#include "treemesh/stuffing/stuffing.h"
#include "treemesh/surface/surface_features.h"

namespace treemesh::mesh {

enum class BoundaryMode { smooth, exact };

struct Mesh3dParams {
  /// Bound on the side of the finest cells (the band around the surface), model units; the
  /// side used is the largest power of two not above it. <= 0 (default): the larger
  /// bounding-box extent / 32, halved (at most twice) while the mesh boundary comes out
  /// non-manifold (parts of the surface closer than a cell), except with thin_levels > 0,
  /// which refines there instead.
  double min_size = 0;
  /// Largest cell side anywhere, model units. <= 0: no bound (default).
  double max_size = 0;
  /// Optional local size bound (model units) at a point, combined with max_size (the smaller):
  /// a cell is split while its side exceeds size_function(its centre), where the centre is
  /// inside the surface or the cell is within 2 finest sides of it. Non-finite or <= 0 values
  /// are ignored; the finest level stays the band's.
  std::function<double(const Vec<3>&)> size_function;
  /// Optional points to refine around (a 3D point set; mesh3d_points.h): a cell above the finest
  /// level is split while it holds two or more of them (the point octree with bucket capacity 1,
  /// depth-limited by the finest side), so the mesh grades with the points' spacing. Points
  /// outside the root cube are ignored.
  std::vector<Vec<3>> refine_points;
  /// Stuffing parameters (preset). Default: min dihedral, safe: [9.3171, 161.6432] degrees.
  stuffing::StuffingParams stuffing;
  /// Local refinement (docs/mesh3d.md, "Local refinement"): up to this many levels below the
  /// finest, the octree is refined where the surface comes closer to itself than two cells
  /// (thin walls, narrow gaps; surface/thin_parts.h), and, with close_features, where feature
  /// curves come closer to each other than two cells, until they are two cells apart. The
  /// surface then crosses level changes (StuffingParams::graded_surface): no proven angle bound
  /// for the tets there. Default 0 (off).
  int thin_levels = 0;
  /// With thin_levels > 0, also refine (up to thin_levels below the finest) where the surface in
  /// a cell's neighbourhood (the cell grown by two of its children's sides) deviates from flat
  /// by more than this fraction of the cell's side (surface/surface_deviation.h: fillets and
  /// soft creases narrower than a cell; the feature edges of `features` split the pieces, so
  /// the creases the exact mode keeps do not count). <= 0 (default): off. Measured in
  /// docs/mesh3d.md: 0.3 takes fandisk, casting and the screwdriver to within 0.1 cell of the
  /// input in exact mode, but costs fandisk one curve and anchor four; on scans in the smooth
  /// mode the refined band leaves the proven range (armadillo [8.71, 177.04]).
  double max_deviation = 0;
  /// With thin_levels > 0 and the exact boundary, also refine where feature curves come closer
  /// to each other than two cells (surface/close_features.h). Default off. Measured in
  /// docs/mesh3d.md: every anchor curve matched (32 of 32, Hausdorff 0.18 -> 0.11 cells), but
  /// fandisk loses three curves (two of its curves are 0.1 cells apart).
  bool close_features = false;
  /// Exact boundary with thin_levels 0: when the matching misses a corner or a curve (at most
  /// retry_max_missed of them, in a first run of at most retry_max_tets tets), mesh again with this
  /// many levels of local refinement near thin parts and close feature curves (thin_levels =
  /// retry_levels, close_features) and keep the run that misses fewer features (the first on a tie,
  /// and where the second is refused: a limit, the depth). The statistics are the kept run's, with
  /// `retry`. In [0, 8]; 0: no retry. Measured in docs/mesh3d.md ("Exact boundaries"): anchor 30 ->
  /// 32 of 32 curves (the contract held), bunny00, knot2 and step gain features; casting keeps its
  /// first run.
  int retry_levels = 2;
  /// The retry's bounds: more missed features than this and there is none (scans, whose noise
  /// creases refinement does not mend: armadillo 250 missed, 264 after the retry, 10 s more)...
  std::size_t retry_max_missed = 16;
  /// ... nor when the first run made more tets than this: the second run costs about as much
  /// again (fandisk at 1.6M tets: 2 curves missed, 3 after a retry of 4.9 s on a 5.5 s run).
  std::size_t retry_max_tets = 1000000;
  /// Depth limit of the octree. Default 20; a min_size needing more is a ParameterError.
  int max_depth = 20;
  /// Where the boundary is still non-manifold after the default size's halvings (or at a given
  /// min_size), remove the tets of the smaller fans at each bad edge (manifold_repair.h).
  /// false: an InputError instead.
  bool repair_non_manifold = true;
  /// Run the optional smoothing pass (tet_smoothing.h) at the end: the minimum dihedral only
  /// rises, the maximum never rises, boundary vertices stay on the surface. Default off.
  bool smooth = false;
  /// The smoothing pass's settings (its progress defaults to `progress`): the max phase visits
  /// vertices with an angle above 120 degrees and may trade the smallest angle down to 25 for
  /// it (fandisk [18.31, 145.23] -> [25.00, 126.51] in three rounds; with 135, no trade and two
  /// rounds [27.66, 134.89]).
  /// The bands (the exact mode's feature band, the refined band) keep 135 and no trade, and
  /// aim at 18 / 150 (mesh3d.cpp: band_smoothing).
  TetSmoothParams smoothing{.max_target_angle = 120, .max_phase_min_angle = 25};
  /// With `smooth` (and the smooth boundary): `smooth_rounds` rounds of smoothing, each
  /// followed by flips (tet_flips.h) with `flipping`, which aims at the largest angle.
  bool smooth_flips = true;
  int smooth_rounds = 3;  ///< in [1, 100] (without flips: one), else a ParameterError
  TetFlipParams flipping{.min_target = 24, .max_target = 120};
  /// Boundary: `smooth` (default) keeps stuffing's boundary, which rounds creases and corners
  /// within a cell and tags each boundary triangle by its nearest input triangle; `exact`
  /// matches corners, feature curves and boundary groups (feature_match.h) and optimises the
  /// feature band; with `smooth` the smoothing pass then runs over the whole mesh with corners
  /// and curve vertices pinned and face vertices on their groups (the range only narrows).
  BoundaryMode boundary = BoundaryMode::smooth;
  FeatureParams features;        ///< exact: what counts as a feature (surface_features.h)
  FeatureMatchParams matching;   ///< exact
  CurveChordParams chords;       ///< exact: curve chords split after matching (curve_chords.h)
  /// Output tets and peak memory (mesh_limits.h): estimated after balancing, before the lattice
  /// is built; a LimitError when either would be exceeded. Default: no tet limit, memory 80% of
  /// the machine's.
  MeshLimits limits;
  /// Threads for the parallel stages (lattice, stuffing, boundary tags; core/parallel.h):
  /// 0 (default) all cores, else at most this many. The mesh is the same, bit for bit, for
  /// every count.
  int threads = 0;
  /// Called from the calling thread only.
  ProgressFn progress;
};

/// Mesh3dParams::retry_levels: whether the exact mode meshed again with local refinement.
struct RefineRetryStats {
  bool tried = false, kept = false;
  std::size_t missed_first = 0, missed_refined = 0;  ///< corners + curves not matched
  std::string refused;  ///< why the second run made no mesh (its error), or empty
  double seconds = 0;   ///< the second run's
};

/// The part of the mesh the exact mode's band optimisation ran on (mesh3d.cpp, sub_mesh.h).
struct BandPartStats {
  std::size_t tets = 0;  ///< tets of the band's part (its last run)
  int rings = 0;         ///< rings of tets around the band's vertices in it
  /// Runs of the band's and the release rounds' optimisation, repeated ones included (a run
  /// whose flips would act beyond its part starts again on one with more rings).
  int runs = 0;
};

struct Mesh3dStats {
  std::size_t leaves = 0, lattice_vertices = 0, lattice_tets = 0;
  int thin_levels = 0;  ///< the local refinement's levels in the kept run (with the retry's)
  bool close_features = false;  ///< the kept run refined near close feature curves
  RefineRetryStats retry;
  MeshEstimate estimate;  ///< made after balancing (mesh_limits.h)
  int depth = 0;
  double finest_side = 0;
  int refinements = 0;           ///< default size halved because the boundary came out non-manifold
  std::size_t point_splits = 0;  ///< cells split because they held two or more refine_points
  /// thin_levels: the input triangles with parts closer than two cells to another part of the
  /// surface and those parts (thin_parts.h), the smallest such distance and a point where it was
  /// found, cells split below the finest level, and the smallest leaf side.
  std::size_t thin_triangles = 0, thin_pieces = 0, thin_splits = 0;
  std::size_t deviation_splits = 0;  ///< of thin_splits, for the deviation rule only
  /// thin_levels, exact mode: pieces of feature curves closer than two cells to another curve
  /// (close_features.h; refined like thin parts), the smallest such distance and where.
  std::size_t close_feature_pieces = 0;
  double closest_features = 0;
  Vec<3> closest_features_at{0, 0, 0};
  double thinnest = 0;
  Vec<3> thinnest_at{0, 0, 0};
  double smallest_side = 0;
  /// The refined band: the vertices where stuffing's proof does not reach (graded tets cut by
  /// the surface, stuffing.h graded_vertex) as the output numbers them, and the smoothing that
  /// moved only them after stuffing (the tets around them have no proven bound).
  std::vector<std::uint32_t> refined_vertices;
  TetSmoothStats refined_smooth;
  std::size_t non_manifold_edges = 0;  ///< bad boundary edges of the final stuffing, before repair
  ManifoldRepairStats repair;          ///< tets removed to make the boundary manifold
  std::size_t regions = 0;             ///< face-connected components (region ids 0..regions-1)
  stuffing::StuffingStats stuffing;
  TetSmoothStats smooth;               ///< smooth only
  /// exact only: the features found and how they were matched.
  std::size_t feature_edges = 0, feature_corners = 0, feature_curves = 0;
  double sharpest_convex_crease = 180;  ///< smallest interior dihedral of a feature edge
  FeatureMatchStats matching;
  CurveChordStats chords;
  FeatureReleaseStats release;          ///< exact only: features released (feature_release.h)
  TetFlipStats flips;                   ///< exact only: the band's 2-3 / 3-2 flips
  BandPartStats band_part;              ///< exact only: where the band's optimisation ran
  double refine_s = 0, lattice_s = 0, stuffing_s = 0, repair_s = 0, tags_s = 0;
  double thin_s = 0;  ///< thin_levels: finding the thin parts (part of refine_s)
};

/// The default finest side is the larger bounding-box extent over this.
inline constexpr double kDefaultCellsAcross = 32;

/// finest_side_for(h) (band_refine.h): the finest side used for a bound h.

/// Meshes the inside of a closed surface (even-odd rule for nested components). Tets positively
/// oriented, region id = face-connected component by decreasing volume (tet_regions.h); boundary
/// triangles outward with the tag of the nearest input triangle.
/// Precondition: check_closed_surface(s). @throws ParameterError, InputError.
TREEMESH_API TetMesh mesh_surface(const TriangleSurface& s, const Mesh3dParams& params = {},
                                  Mesh3dStats* stats = nullptr);

/// mesh_surface's boundary tags (smooth boundary): each boundary triangle of m gets the tag
/// (s.triangle_tag, 0 without) of the input triangle nearest to its centroid (the mean of its
/// vertices in facet order), and m.marker_names the surface's tag_names. A face's tag depends on
/// its three points only, so a part of the mesh (a distributed piece) gets the tags the whole
/// mesh would. `index` is SurfaceIndex(s). O(#B log #T).
TREEMESH_API void tag_boundary(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index);

}  // namespace treemesh::mesh
