#pragma once
/// @file quad_templates.h
/// The triangulation templates of a leaf of a face-balanced quadtree (de Berg et al. ch. 14).
/// In a balanced tree each side of a leaf carries at most one extra vertex, its midpoint (when
/// the neighbour across that side is split). Sides are numbered
///
///        side 2 (top)
///     c3 ----m2---- c2
///      |            |
///   m3 | side 3     | side 1  m1        mask bit i set: side i has its midpoint m_i
///      |            |
///     c0 ----m0---- c1
///        side 0 (bottom)
///
/// mask 0: two triangles split by the diagonal c0-c2; any other mask: a centre vertex joined to
/// every boundary vertex (corners and midpoints), 4 + popcount(mask) triangles. Every triangle is
/// right isosceles (angles 45, 45, 90), counter-clockwise.

#include <array>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::mesh {

using Triangle2 = std::array<Vec<2>, 3>;

/// The template for a side-midpoint mask (0..15) in the given square; appends to `out`.
TREEMESH_API void template_triangles(int mask, const Box<2>& cell, std::vector<Triangle2>& out);

/// Bit i set when the neighbour across side i of leaf n is split (so side i has its midpoint).
/// Precondition: t is face balanced.
TREEMESH_API int midpoint_mask(const tree::Quadtree& t, tree::NodeId n);

}  // namespace treemesh::mesh
