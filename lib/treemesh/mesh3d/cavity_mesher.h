#pragma once
/// @file cavity_mesher.h
/// The seam between the point-vertex step (point_vertices.h) and whatever tetrahedralizes its
/// cavity. The mesher hands over a piecewise linear complex (the cavity's boundary triangles and
/// the free points to insert) and gets tets back; it never names the engine. The CLI and the
/// benchmarks plug in TetGen (peers/tetgen_peer.h: tetgen_cavity_mesher); tests may plug in
/// anything that keeps the contract below.

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

/// A closed cavity: `points` are the boundary triangles' corners followed by the free points to
/// insert; `triangles` index into `points` and must be kept whole (no boundary Steiner points).
struct CavityPlc {
  std::vector<Vec<3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Tetrahedralizes a CavityPlc. The result lists the PLC's points first, in their order, then
/// any interior Steiner points; tets are positively oriented and cover the cavity (tets outside
/// it, e.g. of an enclosed pocket, are allowed: the caller drops them). Throws on failure.
using CavityMesher = std::function<TetMesh(const CavityPlc&)>;

}  // namespace treemesh::mesh
