#pragma once
/// @file point_vertices.h
/// Makes given points vertices of a tet mesh by the hybrid of docs/mesh3d.md ("Point sets"):
/// the template (lattice) tets near the points are removed and TetGen (-pq1.414Y) meshes the
/// cavity with the points inside, keeping the cavity's boundary triangles as they are, so that
/// the two parts conform.
///
///   locate each point (the tet holding it; L = that tet's longest edge)
///   -> cavity: every tet whose bounding box meets the cube [p - f L, p + f L] (f = cavity_factor)
///   -> PLC: the cavity's boundary triangles + the points -> TetGen (no boundary Steiner points)
///   -> keep TetGen's tets inside the cavity (a centroid test; pockets of kept tets that the
///      cavity encloses are dropped) -> merge, boundary faces and markers carried over
///
/// Every kept template tet stays as it was (with its dihedral bounds); the cavity tets have
/// TetGen's quality, which is reported, not guaranteed. A point is inserted when it lies in a
/// tet (barycentric coordinates >= -1e-9) and not on a boundary face (a coordinate within 1e-9
/// of 0 whose opposite face is a boundary face); points outside or on the boundary and exact
/// duplicates are counted and skipped.

#include <cstddef>
#include <string>
#include <vector>

#include "treemesh/core/vec.h"
#include "treemesh/mesh/simplex_mesh.h"

namespace treemesh::mesh {

struct PointVertexParams {
  /// Cavity half-width around a point, in longest edges of the tet holding it (>= 0.5).
  double cavity_factor = 1.0;
  /// TetGen switches for the cavity ('Y' keeps its boundary and is always added, with Q and z).
  std::string tetgen_switches = "pq1.414";
};

struct PointVertexStats {
  std::size_t points = 0;      ///< given
  std::size_t duplicates = 0;  ///< exact repeats, skipped
  std::size_t outside = 0;     ///< outside the mesh or on its boundary, skipped
  std::size_t inserted = 0;    ///< now mesh vertices
  std::size_t cavity_tets = 0, cavity_components = 0;
  std::size_t cavity_boundary_triangles = 0;
  std::size_t strip_tets = 0;      ///< TetGen's tets kept
  std::size_t steiner_points = 0;  ///< TetGen's added interior vertices
  double tetgen_s = 0;
};

/// Inserts `points` into m (positively oriented tets, boundary faces listed). The boundary keeps
/// its faces and markers; cell regions of TetGen's tets are those of the cavity they fill
/// (the removed tet holding their centroid); vertices no tet uses any more are removed.
/// TetGen's tets come last: the last stats->strip_tets cells.
/// @throws ParameterError for cavity_factor < 0.5 or bad switches; Error if TetGen fails or
/// does not keep the input points in order (a bug).
void insert_points_as_vertices(TetMesh& m, const std::vector<Vec<3>>& points,
                               const PointVertexParams& params = {},
                               PointVertexStats* stats = nullptr);

}  // namespace treemesh::mesh
