#pragma once
/// @file simplex_mesh.h
/// The mesh every mesher produces and every writer and checker takes: vertices, positively
/// oriented simplices (triangles in 2D, tetrahedra in 3D) with a region id each, and the
/// boundary facets (edges in 2D, triangles in 3D) with a marker each.
///
/// Orientation: triangles (a, b, c) counter-clockwise; tetrahedra (a, b, c, d) with
/// det[b - a, c - a, d - a] > 0. Boundary facets are listed with the orientation they have as
/// a face of their simplex (outward normal by the right-hand rule in 3D; in 2D the domain lies
/// to the left of the edge a -> b).

#include <array>
#include <cstdint>
#include <vector>

#include "treemesh/core/vec.h"

namespace treemesh::mesh {

template <int Dim>
struct SimplexMesh {
  static constexpr int kDim = Dim;
  using Cell = std::array<std::uint32_t, Dim + 1>;
  using Facet = std::array<std::uint32_t, Dim>;

  std::vector<Vec<Dim>> vertices;     ///< #V
  std::vector<Cell> cells;            ///< #C
  std::vector<int> cell_region;       ///< #C, region id (0 = default region)
  std::vector<Facet> boundary;        ///< #B boundary facets (and interior constrained ones)
  std::vector<int> boundary_marker;   ///< #B marker (segment marker in 2D, surface tag in 3D)
};

using TriMesh = SimplexMesh<2>;
using TetMesh = SimplexMesh<3>;

}  // namespace treemesh::mesh
