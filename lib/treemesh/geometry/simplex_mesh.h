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
#include <map>
#include <string>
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
  /// Names of regions and markers, when the input named them: region_names[r] names region r,
  /// marker_names[k] marker k (absent or "": unnamed; the writers then say "region_r",
  /// "marker_k"). E.g. the boundary groups of a surface (OBJ groups, STL solids, .msh physical
  /// names) become marker names.
  std::map<int, std::string> region_names;
  std::map<int, std::string> marker_names;
};

/// The name of region r of m: region_names[r] when set, else "region_r".
template <int Dim>
std::string region_name(const SimplexMesh<Dim>& m, int r) {
  const auto it = m.region_names.find(r);
  return it != m.region_names.end() && !it->second.empty() ? it->second
                                                           : "region_" + std::to_string(r);
}

/// The name of marker k of m: marker_names[k] when set, else "marker_k".
template <int Dim>
std::string marker_name(const SimplexMesh<Dim>& m, int k) {
  const auto it = m.marker_names.find(k);
  return it != m.marker_names.end() && !it->second.empty() ? it->second
                                                           : "marker_" + std::to_string(k);
}

/// Removes the vertices no cell uses, keeping the order of the others (so vertices that came
/// first, e.g. the input's, keep their relative order) and renumbering cells and facets.
/// Facets naming a removed vertex are dropped. O(#V + #C + #B).
template <int Dim>
void compact_vertices(SimplexMesh<Dim>& m) {
  constexpr std::uint32_t kGone = 0xffffffffu;
  std::vector<std::uint32_t> to(m.vertices.size(), kGone);
  for (const auto& c : m.cells)
    for (auto v : c) to[v] = 0;
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < to.size(); ++i)
    if (to[i] == 0) {
      to[i] = next;
      m.vertices[next++] = m.vertices[i];
    }
  m.vertices.resize(next);
  for (auto& c : m.cells)
    for (auto& v : c) v = to[v];
  std::size_t k = 0;
  for (std::size_t f = 0; f < m.boundary.size(); ++f) {
    bool ok = true;
    for (auto v : m.boundary[f]) ok = ok && to[v] != kGone;
    if (!ok) continue;
    for (auto& v : m.boundary[f]) v = to[v];
    m.boundary[k] = m.boundary[f];
    m.boundary_marker[k++] = m.boundary_marker[f];
  }
  m.boundary.resize(k);
  m.boundary_marker.resize(k);
}

using TriMesh = SimplexMesh<2>;
using TetMesh = SimplexMesh<3>;

/// The key of the undirected edge {a, b}: min in the high, max in the low 32 bits.
inline std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

/// Six times the signed volume of tet (p, q, r, s): det[q - p, r - p, s - p] (> 0 positive).
inline double volume6(const Vec<3>& p, const Vec<3>& q, const Vec<3>& r, const Vec<3>& s) {
  const double ux = q[0] - p[0], uy = q[1] - p[1], uz = q[2] - p[2];
  const double vx = r[0] - p[0], vy = r[1] - p[1], vz = r[2] - p[2];
  const double wx = s[0] - p[0], wy = s[1] - p[1], wz = s[2] - p[2];
  return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

/// Six times the signed volume of tet c of m.
inline double volume6(const TetMesh& m, const TetMesh::Cell& c) {
  return volume6(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]);
}

}  // namespace treemesh::mesh
