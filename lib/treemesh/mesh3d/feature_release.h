#pragma once
/// @file feature_release.h
/// The exact-boundary mode's last resort (docs/mesh3d.md, "Released features"): after the
/// feature band's optimisation, a tet that is still outside a dihedral range (the stuffing
/// preset's proven one) and has a corner or curve vertex holds that vertex where the feature
/// put it. Such vertices are released: each becomes a face vertex on the group most of its
/// boundary triangles carry (FeatureConstraints::release), so the next optimisation may move
/// it over the surface. Its corner, or its curve, then counts as not matched, and the place is
/// named in the problems (nothing is merged silently). The caller optimises the band again.
///
///   released: one vertex of each tet outside [min_dihedral, max_dihedral] that has a corner
///             or curve vertex: one of its worst edge (the dihedral angle farthest out of the
///             range), a curve vertex before a corner, else the tet's first curve vertex, else
///             its first corner; onto the group most of its boundary triangles carry (none:
///             it stays, counted in `kept`)

#include <cstddef>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/mesh3d/feature_match.h"

namespace treemesh::mesh {

struct FeatureReleaseStats {
  std::size_t corners = 0;         ///< corner vertices released
  std::size_t curve_vertices = 0;  ///< curve vertices released
  std::size_t curves = 0;          ///< matched curves with a vertex or an end corner released
  std::size_t kept = 0;            ///< chosen vertices with no boundary triangle (not released)
  std::size_t rounds = 0;          ///< release rounds that released something
};

/// Releases the corner and curve vertices of m's tets outside [min_dihedral, max_dihedral]
/// degrees (see the file comment), updates `stats` (corners_matched, curves_matched, problems)
/// and `release`, and returns the released vertices, ascending (none: nothing to release).
TREEMESH_API std::vector<std::uint32_t> release_features(const TetMesh& m, FeatureConstraints& fc,
                                                         double min_dihedral, double max_dihedral,
                                                         FeatureMatchStats& stats,
                                                         FeatureReleaseStats& release);

}  // namespace treemesh::mesh
