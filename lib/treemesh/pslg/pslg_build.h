#pragma once
/// @file pslg_build.h
/// Building a Pslg in code, without a file: from closed polygons (an outline and its inner
/// rings) or from bare points. The result has `source` empty and every `*_line` 0, so messages
/// of check_pslg number its elements from 1.

#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/pslg.h"

namespace treemesh::mesh {

/// A PSLG whose segments are the edges of closed polygons.
///
///   ring r = {p0, p1, ..., pk}   ->   segments p0-p1, p1-p2, ..., pk-p0, all with marker r + 1
///
/// Vertices are numbered ring after ring in the given order; a ring's orientation does not
/// matter. A ring whose last point repeats its first exactly (the GeoJSON/WKT habit) is closed
/// once, not twice.
/// @param rings  closed polygons, each of at least 3 distinct consecutive points (model units)
/// @param holes  hole seed points, one inside each region to leave empty
/// @throws InputError when a ring has fewer than 3 points (after dropping a repeated closing
///   point). Geometry is not checked: run check_pslg.
/// Complexity: linear in the number of points.
TREEMESH_API Pslg pslg_from_polygons(const std::vector<std::vector<Vec<2>>>& rings,
                                     const std::vector<Vec<2>>& holes = {});

/// A PSLG of vertices only (no segments, holes or regions), e.g. for a point-set triangulation.
TREEMESH_API Pslg pslg_from_points(const std::vector<Vec<2>>& points);

}  // namespace treemesh::mesh
