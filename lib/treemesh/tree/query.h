#pragma once
/// @file query.h
/// Point queries on an Orthtree: all points in a box, and the nearest point.

#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

/// Work done by a query, for benchmarks and the docs.
struct QueryStats {
  std::size_t nodes_visited = 0;
  std::size_t points_tested = 0;
};

/// Ids of all live points p with box.lo <= p <= box.hi (closed box), in leaf order.
/// Visits only nodes whose cells meet the box. O(visited nodes + tested points).
template <int Dim>
TREEMESH_API std::vector<PointId> points_in_box(const Orthtree<Dim>& t, const Box<Dim>& box,
                                                QueryStats* stats = nullptr);

/// The live point nearest to q (Euclidean), or kNoPoint for a tree without points; ties go to
/// the smaller id. Best-first search over cells ordered by their distance to q (q may lie
/// outside the root).
template <int Dim>
TREEMESH_API PointId nearest_point(const Orthtree<Dim>& t, const typename Orthtree<Dim>::Point& q,
                                   QueryStats* stats = nullptr);

}  // namespace treemesh::tree
