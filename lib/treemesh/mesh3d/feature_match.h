#pragma once
/// @file feature_match.h
/// The exact-boundary step of the 3D mesher (docs/mesh3d.md, "Exact boundaries"): after
/// stuffing, boundary vertices of the tet mesh are moved onto the input's corners, feature
/// curves and boundary groups, so that
///   - every corner is a mesh vertex at its input position,
///   - every feature curve is a chain of mesh boundary edges with its vertices on the curve,
///   - every other boundary vertex lies on the triangles of its patch's group (the boundary
///     triangles between matched curves form patches; each patch takes the group most of its
///     triangles are nearest to), and every boundary triangle carries its patch's group as
///     marker.
///
///   corners: the nearest free boundary vertex within `search_radius` finest cells that can move
///            there without inverting a tet
///   curves:  a shortest path over boundary edges between the end corners' vertices (loops: two
///            halves through the vertex nearest the loop's midpoint), through boundary vertices
///            within `search_radius` cells of the curve, cost = length x (1 + (distance to the
///            curve / (h / 4))^2), through vertices that can move onto their nearest curve
///            points; they move there (where one would not be beyond its predecessor along the
///            curve, evenly between its neighbours)
///   patches: flood fill of the boundary triangles across unmatched edges; vertices projected
///            onto their group (group_index.h)
///
/// No vertex moves farther than the search radius. A move that would invert a tet, or take a
/// tet's smallest dihedral angle below `angle_floor` (or lower it where it is below already), is
/// not made; the vertex's interior neighbours are first relaxed
/// (to their neighbours' centroid) and dragged along (half the move), twice, before it gives up.
/// Tets the move would flatten against the boundary (all four vertices on it, two boundary
/// faces, their other two faces meeting at an edge off the boundary) are peeled first: removed,
/// their two inner faces becoming boundary faces, so the boundary stays a closed manifold. What
/// cannot be matched is counted and named in `problems` (place and reason); nothing is merged
/// silently. Deterministic. Near-linear: hash grid and index lookups, no scans over all boundary
/// vertices per feature.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/group_index.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {

struct FeatureMatchParams {
  /// How far (in finest cells) a corner or curve may look for boundary vertices. > 0.
  double search_radius = 2;
  /// No move may take a tet's smallest dihedral angle below this (degrees), or lower it where
  /// it is below already. Stuffing's tets start above it, so the exact mode's mesh has every
  /// dihedral angle >= angle_floor. A higher floor refuses more moves (fewer features matched).
  /// In [0, 60).
  double angle_floor = 1;
  /// After matching, optimise the feature band (the moved vertices and their neighbours, and
  /// the vertices of every tet outside [band_min_target, band_max_target] degrees, wherever it
  /// is): the smoothing pass of tet_smoothing.h with corners fixed, curve vertices sliding along
  /// their curves and face vertices on their groups. The minimum dihedral angle only rises.
  bool optimise = true;
  /// With optimise: tets outside this range join the band (stuffing's own, away from the
  /// features, included), so the optimisation aims at the 18 / 150 degrees everywhere.
  double band_min_target = 18, band_max_target = 150;
  /// With optimise: then 2-3 / 3-2 flips and edge removals in the band (tet_flips.h) toward
  /// 18 / 150 degrees; vertices do not change, boundary triangles only within one group, the
  /// band's worst quality only rises.
  bool flips = true;
  /// With flips: their boundary edge removals may also bend across a curved face of one group
  /// by up to this many degrees (tet_flips.h boundary_bend; the domain changes by a boundary
  /// sliver each, its four vertices on the group). 0: flat faces only. In [0, 90). Measured
  /// (docs/mesh3d.md): casting [14.43, 166.05] -> [15.99, 158.37], fandisk's largest angle
  /// 146.80 -> 144.61, the Hausdorff distances unchanged.
  double bend_flip_angle = 15;
  /// With optimise: corners and curve vertices of tets still outside the stuffing preset's
  /// proven dihedral range after it are released (feature_release.h) and the band optimised
  /// again, up to this many times. 0: never (every matched feature stays, whatever its tets).
  /// In [0, 8].
  int release_rounds = 3;
  /// With optimise: the band's optimisation runs on the tets around the vertices it may move
  /// or flip at, and this many rings of tets more (mesh3d.cpp optimise_band, sub_mesh.h); a run
  /// whose flips would reach beyond them starts again with more. The result is the same for
  /// every value; 2 needed no second start on the corpus (fandisk at 1.6M tets: a part of
  /// 267k tets). -1: the whole mesh. In [-1, 64].
  int band_part_rings = 2;
};

/// Something the exact mode could not do, and where.
struct FeatureProblem {
  std::string what;
  Vec<3> where{0, 0, 0};
};

struct FeatureMatchStats {
  std::size_t corners = 0, corners_matched = 0;
  std::size_t curves = 0, curves_matched = 0;
  std::size_t curve_vertices = 0;  ///< mesh vertices placed on curves (corners not counted)
  std::size_t patches = 0;
  std::size_t face_vertices = 0;        ///< boundary vertices projected onto their group
  std::size_t refused_moves = 0;        ///< moves not made (they would invert a tet)
  std::size_t curve_detours = 0;        ///< runs of refused curve vertices replaced by another path
  std::size_t peeled_tets = 0;          ///< boundary tets a move flattened, removed
  std::size_t straddling_vertices = 0;  ///< vertices between patches of two groups, off every curve
  double max_move = 0;                  ///< largest vertex move, model units
  /// Every vertex the matching moved (boundary and interior), ascending: the tets around them
  /// form the feature band, the others keep the stuffing's proven dihedral range.
  std::vector<std::uint32_t> moved;
  std::vector<FeatureProblem> problems;  ///< the first 100
  std::size_t problem_count = 0;
  double seconds = 0;
};

/// Where each vertex of a matched mesh may move, for the optimisation that follows matching:
/// corners nowhere; curve vertices along their curve, within a window from 40% of the way back
/// to their predecessor on it to 40% of the way to their successor (so neighbours never cross);
/// face vertices on their group; interior vertices freely; vertices away from the features not
/// at all (so the tets there keep the stuffing's proven range). Curve vertices count as pinned
/// (pinned()) all the same: flips keep the curve's edges, and the whole-mesh smoothing of
/// --smooth keeps them fixed. Refers to the surface, which must outlive it.
class TREEMESH_API FeatureConstraints {
 public:
  FeatureConstraints() = default;
  /// Vertices that must not move (corners, boundary vertices that matched nothing, and every
  /// vertex outside the feature band), ascending.
  const std::vector<std::uint32_t>& fixed() const { return fixed_; }
  /// The vertices that may move, ascending.
  const std::vector<std::uint32_t>& movable() const { return movable_; }
  /// Vertices that must not move wherever the optimisation runs: corners, curve vertices and
  /// boundary vertices that matched nothing (straddling two groups), ascending.
  const std::vector<std::uint32_t>& pinned() const { return pinned_; }
  /// The curve vertices that may slide along their curves (movable, and pinned), ascending.
  const std::vector<std::uint32_t>& sliding() const { return sliding_; }
  /// The curve vertex v is on (an index into SurfaceFeatures::curves), or -1.
  int curve_of(std::uint32_t v) const {
    return v < where_.size() && where_[v] >= 0 ? where_[v] : -1;
  }
  /// Curve c's points (a loop repeats its first point last).
  const std::vector<Vec<3>>& curve_points(int c) const {
    return curves_[static_cast<std::size_t>(c)].p;
  }
  /// The piece of its curve a sliding curve vertex stays on, or null.
  const std::vector<Vec<3>>* window(std::uint32_t v) const {
    const auto it = windows_.find(v);
    return it == windows_.end() ? nullptr : &it->second;
  }
  void set_window(std::uint32_t v, std::vector<Vec<3>> w) { windows_[v] = std::move(w); }
  /// Adds vertex v (the largest id so far) as a fixed, pinned vertex on curve c: a vertex
  /// inserted on a curve (curve_chords.h).
  void add_fixed_curve_vertex(std::uint32_t v, int c);
  /// Makes the existing face vertex v a fixed, pinned vertex on curve c (curve_chords.h's
  /// snap: the caller has put it on the curve). @throws ParameterError for a corner or curve
  /// vertex.
  void pin_to_curve(std::uint32_t v, int c);
  /// Whether v is a boundary vertex on a group that may move (not a corner, not on a curve,
  /// not pinned).
  bool is_face_vertex(std::uint32_t v) const;
  /// Whether v is a corner's vertex (fixed at the corner).
  bool is_corner(std::uint32_t v) const { return v < corner_.size() && corner_[v] != 0; }
  /// The group (a triangle tag, group_index.h) a face vertex is on, or -1.
  int group_of(std::uint32_t v) const {
    return v < where_.size() && where_[v] < 0 && where_[v] != kNowhere ? -1 - where_[v] : -1;
  }
  /// The number of feature curves, and whether the matching matched curve c (every one of its
  /// points on a chain of boundary edges) and none of its vertices was released since.
  std::size_t curve_count() const { return curves_.size(); }
  bool curve_matched(int c) const {
    return c >= 0 && static_cast<std::size_t>(c) < curve_ok_.size() && curve_ok_[c] != 0;
  }
  /// Releases corner or curve vertex v (feature_release.h): it becomes a face vertex on
  /// `group` (a triangle tag) that may move; its curve no longer counts as matched. Returns
  /// the curve it was on, or -1 for a corner.
  /// @throws ParameterError when v is neither or no triangle has tag `group`.
  int release(std::uint32_t v, int group);
  /// After a corner's release: the matched curves that end at p (the corner's position) no
  /// longer count as matched. Returns them.
  std::vector<int> unmatch_curves_ending_at(const Vec<3>& p);
  /// For TetSmoothParams::boundary_projection. Not for concurrent calls: it keeps each face
  /// vertex's last triangle as the next search's hint.
  Vec<3> project(std::uint32_t v, const Vec<3>& x, Vec<3>* normal) const;

 private:
  friend class FeatureConstraintsBuilder;
  static constexpr int kNowhere = -2147483647 - 1;
  struct Curve {
    std::vector<Vec<3>> p;
  };
  const TriangleSurface* s_ = nullptr;
  std::shared_ptr<const GroupIndex> groups_;
  std::vector<Curve> curves_;
  std::vector<int> where_;  ///< per vertex: curve index (>= 0), -1 - group (face), or kNowhere
  /// Curve vertices that may slide: the piece of their curve they stay on.
  std::unordered_map<std::uint32_t, std::vector<Vec<3>>> windows_;
  std::vector<std::uint32_t> fixed_, movable_, pinned_, sliding_;
  std::vector<char> corner_;               ///< per vertex: a corner's vertex
  std::vector<char> curve_ok_;             ///< per curve: matched
  mutable std::vector<std::size_t> last_;  ///< per vertex: the triangle project() last chose
};

/// Moves boundary vertices of m onto the features `f` of surface `s` (see above) and sets the
/// boundary markers to the matched groups; `h` is the finest cell side. Tets stay positively
/// oriented (peeled tets removed, the boundary recomputed, unused vertices dropped). @throws
/// ParameterError for search_radius <= 0.
TREEMESH_API void match_features(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                                 const SurfaceFeatures& f, double h,
                                 const FeatureMatchParams& params = {},
                                 FeatureMatchStats* stats = nullptr,
                                 FeatureConstraints* constraints = nullptr);

}  // namespace treemesh::mesh
