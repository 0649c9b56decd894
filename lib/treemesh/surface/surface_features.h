#pragma once
/// @file surface_features.h
/// The sharp features of a closed triangle surface, the input of the exact-boundary mode
/// (docs/mesh3d.md, "Features"): feature edges, the corners where they end or meet, and the
/// feature curves that chain them.
///
/// Rules:
/// - A surface edge (two triangles) is a feature edge when
///   - its two triangles carry different tags (a border between boundary groups), or
///   - their normals turn by more than `feature_angle` degrees (0 turns this test off), or
///   - the user lists it (`user_edges`, vertex index pairs).
/// - A corner is a vertex with one feature edge (a curve's end), three or more (curves meet),
///   or two that turn by more than `feature_angle` (a kink; also off at 0).
/// - A feature curve is a maximal chain of feature edges whose inner vertices are not corners:
///   from a corner to a corner, or a closed loop without a corner (a cylinder's rim).
/// - Each feature edge has its interior dihedral angle (inside the solid): below 180 degrees
///   convex, above concave, 180 on a flat group border. The inside side of each component is
///   found with the surface index (its orientation may be either way: surface_check.h).
///
/// Deterministic: corners ascending, curves in order of their first edge (from corners in
/// ascending order, then loops from their smallest vertex).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {

struct FeatureParams {
  /// Normal turn (degrees) above which an edge is a crease; 0: no angle test. In [0, 180).
  double feature_angle = 30;
  /// Extra feature edges (vertex index pairs of surface edges).
  std::vector<std::array<std::uint32_t, 2>> user_edges;
};

struct FeatureEdge {
  std::uint32_t a, b;         ///< vertices, a < b
  std::uint32_t t0, t1;       ///< the two triangles
  double dihedral = 180;      ///< interior dihedral angle, degrees (< 180 convex)
  bool group_border = false;  ///< the two triangles' tags differ
  bool user = false;          ///< listed in user_edges
};

struct FeatureCurve {
  std::vector<std::uint32_t> vertices;  ///< in order; a loop repeats its first vertex last
  std::vector<std::uint32_t> edges;     ///< indices into SurfaceFeatures::edges, in order
  bool closed = false;                  ///< a loop without a corner
};

struct SurfaceFeatures {
  std::vector<FeatureEdge> edges;      ///< sorted by (a, b)
  std::vector<std::uint32_t> corners;  ///< ascending
  std::vector<FeatureCurve> curves;
  double sharpest_convex = 180;   ///< smallest interior dihedral of a feature edge
  double sharpest_concave = 180;  ///< largest interior dihedral (> 180: concave)
  std::size_t group_border_edges = 0, crease_edges = 0, user_edges = 0;
};

/// The features of `s` (closed, manifold, consistently oriented per component: run
/// check_closed_surface first); `index` is s's surface index.
/// @throws ParameterError for feature_angle outside [0, 180) or a user edge that is not an edge
/// of s (naming it). O(T log T), plus one inside query per component.
TREEMESH_API SurfaceFeatures detect_features(const TriangleSurface& s, const SurfaceIndex& index,
                                             const FeatureParams& params = {});

}  // namespace treemesh::mesh
