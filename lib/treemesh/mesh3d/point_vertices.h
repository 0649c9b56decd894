#pragma once
/// @file point_vertices.h
/// Makes given points vertices of a tet mesh by the hybrid of docs/mesh3d.md ("Point sets"):
/// the template (lattice) tets near the points are removed and a cavity mesher (cavity_mesher.h;
/// the CLI uses TetGen -pq1.414Y) meshes the cavity with the points inside, keeping the cavity's
/// boundary triangles as they are, so that the two parts conform.
///
///   locate each point (the tet holding it; L = that tet's longest edge)
///   -> cavity: every tet whose bounding box meets the cube [p - f L, p + f L] (f = cavity_factor)
///   -> PLC: the cavity's boundary triangles + the points -> cavity mesher (no boundary Steiner
///      points) -> keep its tets inside the cavity (a centroid test; pockets of kept tets that the
///      cavity encloses are dropped) -> merge, boundary faces and markers carried over
///
/// Every kept template tet stays as it was (with its dihedral bounds); the cavity tets have
/// the cavity mesher's quality, which is reported, not guaranteed. A point is inserted when it lies in a
/// tet (barycentric coordinates >= -1e-9) and not on a boundary face (a coordinate within 1e-9
/// of 0 whose opposite face is a boundary face); points outside or on the boundary and exact
/// duplicates are counted and skipped.

#include <cstddef>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/mesh3d/cavity_mesher.h"

namespace treemesh::mesh {

struct PointVertexParams {
  /// Cavity half-width around a point, in longest edges of the tet holding it (>= 0.5).
  double cavity_factor = 1.0;
  /// Meshes the cavity (required when a point is to be inserted; e.g.
  /// peers::tetgen_cavity_mesher()).
  CavityMesher cavity_mesher;
};

struct PointVertexStats {
  std::size_t points = 0;      ///< given
  std::size_t duplicates = 0;  ///< exact repeats, skipped
  std::size_t outside = 0;     ///< outside the mesh or on its boundary, skipped
  std::size_t inserted = 0;    ///< now mesh vertices
  std::size_t cavity_tets = 0, cavity_components = 0;
  std::size_t cavity_boundary_triangles = 0;
  std::size_t strip_tets = 0;      ///< the cavity mesher's tets kept
  std::size_t steiner_points = 0;  ///< the cavity mesher's added interior vertices
  double cavity_mesher_s = 0;      ///< wall time of the cavity mesher
};

/// Inserts `points` into m (positively oriented tets, boundary faces listed). The boundary keeps
/// its faces and markers; cell regions of the cavity mesher's tets are those of the cavity they
/// fill (the removed tet holding their centroid); vertices no tet uses any more are removed.
/// The cavity mesher's tets come last: the last stats->strip_tets cells.
/// @throws ParameterError for cavity_factor < 0.5 or no cavity_mesher; Error if the cavity
/// mesher fails or does not keep the input points in order.
TREEMESH_API void insert_points_as_vertices(TetMesh& m, const std::vector<Vec<3>>& points,
                                            const PointVertexParams& params = {},
                                            PointVertexStats* stats = nullptr);

}  // namespace treemesh::mesh
