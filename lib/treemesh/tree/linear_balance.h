#pragma once
/// @file linear_balance.h
/// 2:1 balance of the linear (Morton-ordered, leaf-only) tree of linear_octree.h: the same
/// definition and the same result as the pointer tree's `balance` (balance.h), for the same
/// three kinds of contact (direction.h): the unique coarsest refinement in which leaves that
/// touch across a constrained contact differ by at most one level.
///
/// Algorithm (sorted keys, level by level, deepest first; in the spirit of Sundar, Sampath and
/// Biros 2008 and of p4est's seeds, Isaac, Burstedde and Ghattas 2012): the balanced tree is the
/// coarsest one in which every internal cell P of level j >= 1 has its constrained neighbour
/// cells of level j present as cells of the tree, that is, their parents are internal. So the
/// set I(j-1) of internal cells of level j - 1 is the parents of I(j), of the constrained
/// neighbours of I(j), and of the input's leaves of level j. Each set is kept sorted, as
/// (parent key, child mask) records, one per sibling group: the parents and the neighbours that
/// stay within a sibling group's own parent come out of a scan in key order, only the
/// neighbours across it (at most 6 records per group in 3D for faces) need a sort, and a merge
/// of three sorted lists gives the next level. The leaves are then emitted by a depth-first walk
/// over the records (Morton order): input leaves that stay are copied (in runs where they are
/// siblings), and the points of an input leaf that balance splits are partitioned among its new
/// leaves by the children's split planes (the tie rule of orthtree.h: p <= mid goes low).
///
/// Time O(L + m + p d) for L input leaves, m internal cells of the result, p points in split
/// leaves and d levels of splitting (the cross records are sorted by LSD radix passes of 11
/// bits per level: at most 6 passes in 3D); memory O(m) besides the result. One thread.

#include <span>

#include "treemesh/core/export.h"
#include "treemesh/tree/direction.h"
#include "treemesh/tree/linear_octree.h"

namespace treemesh::tree {

struct LinearBalanceParams {
  /// Which contacts are constrained. Default `face` (the lecture's, CGAL grade's, p4est's
  /// P8EST_CONNECT_FACE).
  BalanceKind kind = BalanceKind::face;
};

/// The 2:1 balanced refinement of t. `points` are t's build input (they place the points of a
/// split leaf in its children). The result has t's root cube, capacity and max depth, and the
/// pointer tree's leaves after `balance` (same levels, cells and point sets, `same_leaves`);
/// its leaves may hold fewer points than the capacity allows (balance splits them), so
/// `is_valid` (linear_validate.h), which checks the build's split rule, does not apply to it.
/// Idempotent: a balanced tree comes back unchanged.
/// @throws InputError when points.size() differs from t.size(), or when a point of a leaf that
///         balance splits is not in that leaf's cell (other points than the build's).
template <int Dim>
TREEMESH_API LinearOrthtree<Dim> balance(const LinearOrthtree<Dim>& t,
                                         std::span<const Vec<Dim>> points,
                                         const LinearBalanceParams& params = {});

}  // namespace treemesh::tree
