#pragma once
/// @file curve_chords.h
/// Exact-boundary mode, after matching (feature_match.h): where a feature curve is curved, the
/// mesh follows it with chords between consecutive curve vertices, and a chord's middle leaves
/// the input polyline by its sagitta. This step splits each chord that leaves it by more than a
/// tolerance at the input vertex farthest from it: the mesh edge (a, b) becomes (a, p), (p, b)
/// with p on the curve exactly, and every tet around the edge becomes two (a -> p in one, b -> p
/// in the other, so orientations and regions carry over, and the two boundary triangles on the
/// edge become four with their markers). A split is kept only when every new tet is positive
/// and within min(min_target, the ring's smallest dihedral angle) and max(max_target, the
/// ring's largest): loose bounds (5 / 175 degrees), since the band's optimisation follows (on
/// fandisk, joint and bracket it ends where it did without the splits; 18 / 150 here refused
/// most splits). p is then a fixed curve vertex, and the windows of a and b are cut so they
/// cannot slide past it. Up to three rounds (a split chord's halves are looked at again).
///
///        a ------------- b            a ----- p ----- b       (p: the input's own vertex)
///          `.         .'                `.    |    .'
///            `-.___.-'  input curve       `-._|_.-'

#include <cstddef>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/mesh3d/feature_match.h"

namespace treemesh::mesh {

struct CurveChordParams {
  /// Chords may leave the curve by this fraction of the median boundary edge length (0: off).
  /// ../shared/tools/check_exact.py allows 5%.
  double tolerance = 0.04;
  /// The quality a split must keep (see the file comment), degrees.
  double min_target = 5, max_target = 175;
  /// p must lie this fraction of the chord's arc away from either end.
  double min_fraction = 0.15;
};

struct CurveChordStats {
  std::size_t chords_over = 0;  ///< chords over the tolerance at the start
  std::size_t splits = 0;       ///< chords split (vertices inserted or snapped)
  std::size_t snaps = 0;        ///< of the splits, by a nearby face vertex moved onto the curve
  std::size_t refused = 0;      ///< splits not made: a new tet would be worse than allowed
  double tolerance_used = 0;    ///< the tolerance as a fraction (params.tolerance)
  double seconds = 0;
};

/// Splits m's curve chords (see the file comment); new vertices are appended to m.vertices and
/// to *moved (ascending, the feature band). fc gains them as fixed curve vertices.
TREEMESH_API void split_curve_chords(TetMesh& m, FeatureConstraints& fc,
                                     std::vector<std::uint32_t>& moved,
                                     const CurveChordParams& params = {},
                                     CurveChordStats* stats = nullptr);

}  // namespace treemesh::mesh
