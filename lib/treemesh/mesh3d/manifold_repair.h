#pragma once
/// @file manifold_repair.h
/// Makes the boundary of a tet mesh edge-manifold by removing tets.
///
/// Where two parts of the input surface come closer than a lattice cell (a thin plate, a wedge
/// tapering to an edge), stuffing can produce tets that meet along an edge only: the boundary
/// edge then has four (six, ...) boundary triangles, which a closed 2-manifold boundary forbids.
/// The tets around such an edge form separate "fans" (tets linked through faces that contain the
/// edge). The repair keeps the fan of largest volume and removes the others, recomputes the
/// boundary, and repeats until every boundary edge has exactly two boundary triangles.
///
/// Why the result is meaningful: every removed tet has an edge on the boundary, so it lies
/// within one lattice edge of the input surface; the kept tets are untouched, so the dihedral
/// bounds of stuffing still hold; the mesh stays conforming (a subcomplex of a conforming mesh).
/// What is lost is material thinner than a cell, which the lattice cannot represent anyway.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

struct ManifoldRepairStats {
  std::size_t non_manifold_edges = 0;  ///< bad boundary edges found (all passes)
  std::size_t removed_tets = 0;
  double removed_volume = 0;
  int passes = 0;
};

/// Boundary edges used by other than two boundary triangles (edge_key of simplex_mesh.h),
/// ascending. O(#B log #B).
TREEMESH_API std::vector<std::uint64_t> non_manifold_boundary_edges(const TetMesh& m);

/// Removes tets until the boundary is edge-manifold (see above); recomputes m.boundary (markers
/// 0) and drops unreferenced vertices. Region ids of kept tets are kept. Returns false if
/// `max_passes` did not suffice (the mesh is then left as after the last pass).
TREEMESH_API bool repair_non_manifold_edges(TetMesh& m, ManifoldRepairStats* stats = nullptr,
                                            int max_passes = 32);

}  // namespace treemesh::mesh
