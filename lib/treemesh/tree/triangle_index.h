#pragma once
/// @file triangle_index.h
/// A loose octree (loose_orthtree.h, k = 2) over the triangles of a surface, with the three
/// queries the 3D mesher asks of its surface index (surface/surface_index.h, CGAL's AABB tree
/// today): the first crossing of a segment, does a box meet a triangle, the nearest triangle.
/// The inside test (ray parity with exact predicates) is not here: it stays with CGAL.
///
/// Geometry is plain double arithmetic: segment/triangle by Moeller-Trumbore with the edges
/// closed, box/triangle by the 13-axis separating-axis test (Akenine-Moeller), point/triangle
/// distance by Voronoi regions (Ericson, Real-Time Collision Detection 5.1.5). Results agree
/// with exact predicates except within a few ulps of an edge or a box face.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/tree/loose_orthtree.h"
#include "treemesh/tree/object_bounds.h"

namespace treemesh::tree {

using Triangle3 = std::array<Vec<3>, 3>;

/// Parameter t in [0, 1] where segment a -> b meets the closed triangle, or nullopt (a segment in
/// the triangle's plane: nullopt, as for CGAL's first crossing the mesher never needs it).
TREEMESH_API std::optional<double> segment_triangle(const Vec<3>& a, const Vec<3>& b,
                                                    const Triangle3& t);
/// Squared distance from p to the closed triangle.
TREEMESH_API double point_triangle_squared_distance(const Vec<3>& p, const Triangle3& t);
/// Does the closed box meet the closed triangle (separating axes)?
TREEMESH_API bool box_meets_triangle(const Box<3>& box, const Triangle3& t);

/// Parameters of `TriangleIndex`.
struct TriangleIndexParams {
  /// Loose factor (default 2: direct placement, see loose_orthtree.h).
  double k = 2;
  /// Deepest level (default 12; the level of a triangle follows from its size).
  int max_depth = 12;
};

class TREEMESH_API TriangleIndex {
 public:
  /// Indexes `triangles` (indices into `vertices`; both copied).
  /// @throws InputError for an empty set, an index out of range or a non-finite vertex.
  TriangleIndex(std::span<const Vec<3>> vertices,
                std::span<const std::array<std::uint32_t, 3>> triangles,
                const TriangleIndexParams& params = {});

  /// First crossing of segment in -> out with the surface: {triangle, t in [0, 1] from `in`}.
  std::optional<std::pair<std::uint32_t, double>> first_crossing(const Vec<3>& in,
                                                                 const Vec<3>& out,
                                                                 QueryStats* stats = nullptr) const;
  /// Does the closed box meet a triangle?
  bool meets(const Box<3>& b, QueryStats* stats = nullptr) const;
  /// The triangle nearest to p and the squared distance.
  std::pair<std::uint32_t, double> nearest_triangle(const Vec<3>& p,
                                                    QueryStats* stats = nullptr) const;
  const Triangle3& triangle(std::uint32_t i) const { return tris_[i]; }
  std::size_t size() const { return tris_.size(); }
  const LooseOrthtree<3, std::uint32_t>& tree() const { return tree_; }
  /// The bounding box of all triangles.
  const Box<3>& bbox() const { return bbox_; }

 private:
  std::vector<Triangle3> tris_;
  Box<3> bbox_;
  LooseOrthtree<3, std::uint32_t> tree_;
};

}  // namespace treemesh::tree
