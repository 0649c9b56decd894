#pragma once
/// @file surface_edges.h
/// The edge structure of a triangle surface: half-edges grouped by undirected edge, and the
/// connected components it implies. Used by the surface reader (tags of untagged files), the
/// surface checks (surface/surface_check.h) and feature detection.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::mesh {

struct HalfEdge {
  std::uint32_t lo, hi;  // the edge's vertices, lo < hi (lo == hi for a repeated index)
  std::uint32_t tri;
  std::uint8_t slot;     // edge (v[slot], v[(slot + 1) % 3])
  bool forward;          // true when the triangle traverses it from lo to hi
};

/// The 3T half-edges of a triangle surface sorted by undirected edge: group g is one undirected
/// edge with all the triangle sides on it (any number: a closed manifold has two per edge).
class TREEMESH_API SurfaceEdges {
 public:
  /// O(T log T). The triangles' indices are not checked (see surface_check.h).
  explicit SurfaceEdges(const TriangleSurface& s);

  std::size_t groups() const { return begin_.size() - 1; }
  /// The group (undirected edge) of edge `slot` of triangle t.
  std::uint32_t group(std::size_t t, int slot) const { return group_of_[3 * t + slot]; }
  std::size_t size(std::uint32_t g) const { return begin_[g + 1] - begin_[g]; }
  const HalfEdge& at(std::uint32_t g, std::size_t k) const { return edges_[begin_[g] + k]; }

 private:
  std::vector<HalfEdge> edges_;
  std::vector<std::uint32_t> group_of_;  // 3 * tri + slot -> group
  std::vector<std::uint32_t> begin_;     // group -> first half-edge in edges_
};

/// The connected component of every triangle (#triangles entries, components numbered 0, 1,
/// ... in the order of their first triangle: triangle 0 is in component 0).
///
/// Rule: two triangles are connected when they share an edge, i.e. two vertex indices (in
/// either direction, whatever the number of triangles on that edge). Triangles that only share a
/// vertex, or whose vertices merely coincide in space, are in different components.
/// @throws InputError when a triangle names a vertex that does not exist.
/// Complexity: O(T log T).
TREEMESH_API std::vector<int> components(const TriangleSurface& s);

/// The number of undirected edges whose triangles carry different tags (`triangle_tag`): the
/// borders between boundary groups, which the exact-boundary mode keeps as feature curves. 0
/// when the file had no groups (the tags are then the connected components, which share no
/// edge) or one group. The CLI and the Python package choose the exact boundary by default
/// when it is not 0. O(T) when every triangle has the same tag, else O(T log T).
TREEMESH_API std::size_t group_border_edges(const TriangleSurface& s);

/// Orients every triangle the way of its component's first triangle (by index): across every
/// edge with exactly two triangles, the two traverse it in opposite directions afterwards where
/// the component is orientable. Flips triangles by swapping their last two corners; returns how
/// many were flipped. A non-orientable component, or edges with one or more than two triangles,
/// are left for surface/surface_check.h to report. Indices must be valid. O(T log T).
TREEMESH_API std::size_t orient_consistently(TriangleSurface& s);

}  // namespace treemesh::mesh
