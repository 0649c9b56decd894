#pragma once
/// @file tetgen_peer.h
/// TetGen (libtet, Debian's 1.5) as a peer for comparisons: meshes the same closed surface
/// with the given switches, quietly ('Q' is always added; 'z' numbers from 0), and returns a
/// TetMesh with TetGen's orientation fixed to ours (positive volume). `treemesh compare` and the
/// benchmarks use it on surfaces; tetgen_cavity_mesher() plugs it into the point-vertex step
/// (mesh3d/cavity_mesher.h) on a piecewise linear complex of triangles and free points (TetGen's
/// -p input), where the output keeps the input points first, in their order, and appends
/// TetGen's Steiner points.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/mesh3d/cavity_mesher.h"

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
TREEMESH_API mesh::TetMesh tetgen_mesh(const mesh::TriangleSurface& s, const std::string& switches,
                                       TetgenStats* stats = nullptr);
TREEMESH_API mesh::TetMesh tetgen_mesh(const TetgenPlc& plc, const std::string& switches,
                                       TetgenStats* stats = nullptr);

/// The cavity mesher of `treemesh mesh --points-as-vertices`: TetGen with `switches` plus 'Y'
/// (the cavity's boundary triangles kept whole). @throws ParameterError for bad switches.
TREEMESH_API mesh::CavityMesher tetgen_cavity_mesher(const std::string& switches = "pq1.414");

}  // namespace treemesh::peers
