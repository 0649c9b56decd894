#pragma once
/// @file tetgen_peer.h
/// TetGen (libtet, Debian's 1.5) as a peer for comparisons: meshes the same closed surface
/// with the given switches, quietly ('Q' is always added; 'z' numbers from 0), and returns a
/// TetMesh with TetGen's orientation fixed to ours (positive volume). `treemesh compare` and the
/// benchmarks use it on surfaces; the point-set mesher (point_vertices.h) on a piecewise linear
/// complex of triangles and free points (TetGen's -p input), where the output keeps the input
/// points first, in their order, and appends TetGen's Steiner points.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/mesh/simplex_mesh.h"
#include "treemesh/mesh/surface.h"

namespace treemesh::peers {

struct TetgenStats {
  double seconds = 0;  ///< tetrahedralize() wall time
};

/// TetGen's -p input: points (facet corners and free points) and triangular facets.
struct TetgenPlc {
  std::vector<Vec<3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<int> markers;  ///< #triangles, or empty (all 0)
};

/// @throws ParameterError for switches with other characters than letters, digits, . / - +;
/// Error when TetGen fails (its error code in the message).
mesh::TetMesh tetgen_mesh(const mesh::TriangleSurface& s, const std::string& switches,
                          TetgenStats* stats = nullptr);
mesh::TetMesh tetgen_mesh(const TetgenPlc& plc, const std::string& switches,
                          TetgenStats* stats = nullptr);

}  // namespace treemesh::peers
