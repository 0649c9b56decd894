#pragma once
/// @file tetgen_peer.h
/// TetGen (libtet, Debian's 1.5) as a peer for comparisons: meshes the same closed surface
/// with the given switches, quietly ('Q' is always added; 'z' numbers from 0), and returns a
/// TetMesh with TetGen's orientation fixed to ours (positive volume). Not part of the meshing
/// pipeline: `treemesh compare` and the benchmarks use it.

#include <string>

#include "treemesh/mesh/simplex_mesh.h"
#include "treemesh/mesh/surface.h"

namespace treemesh::peers {

struct TetgenStats {
  double seconds = 0;  ///< tetrahedralize() wall time
};

/// @throws ParameterError for switches with other characters than letters, digits, . / - +;
/// Error when TetGen fails (its error code in the message).
mesh::TetMesh tetgen_mesh(const mesh::TriangleSurface& s, const std::string& switches,
                          TetgenStats* stats = nullptr);

}  // namespace treemesh::peers
