#pragma once
/// @file balance.h
/// 2:1 balance: the lecture's BalanceQuadtree worklist algorithm (seed "Balancierung"; de Berg
/// Thm 14.4), in 2D and 3D, for the three kinds of direction.h.
///
/// Algorithm: put all leaves in a list L; while L is not empty, take a leaf v; v must split when,
/// for a constrained direction delta, the neighbour mu = neighbour(v, delta) is as deep as v and
/// one of mu's children touching v is not a leaf. Splitting moves v's points into the children,
/// pushes the children, and pushes every neighbour of v that is a leaf larger than v (it now
/// touches cells two levels smaller).
///
/// A second algorithm gives the same tree faster (`BalanceAlgorithm::ripple`, the default): the
/// tree is balanced iff every internal node P has all its constrained neighbour cells present as
/// nodes of P's level (a leaf adjacent to P's children is then at most one level larger than
/// them). Internal nodes are visited level by level, deepest first; a neighbour region that lies
/// inside a larger leaf gets that leaf split down to P's level. Every split is forced, so both
/// algorithms produce the unique coarsest balanced refinement (tested), but ripple looks at the
/// internal nodes only (1/2^Dim of the tree) and never re-examines a cell.
///
/// Bounds (docs/tree.md): the balanced tree of a tree with m nodes results from at most
/// (3^Dim - 1) m splits (the lecture's charging argument: a split is charged to one of the
/// 3^Dim - 1 surrounding old cells of the same size; 8 in 2D, 26 in 3D), so it has at most
/// m (1 + 2^Dim (3^Dim - 1)) nodes; time O((d + 1) m).

#include <cstddef>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/tree/direction.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

enum class BalanceAlgorithm {
  worklist,  ///< the lecture's BalanceQuadtree
  ripple,    ///< level by level over internal nodes (same result, faster)
};

struct BalanceParams {
  /// Which contacts are constrained. Default `face` (the lecture's definition).
  BalanceKind kind = BalanceKind::face;
  /// Default `ripple`; `worklist` is the lecture's algorithm verbatim.
  BalanceAlgorithm algorithm = BalanceAlgorithm::ripple;
  /// Optional progress callback (stage "balance"; total unknown).
  ProgressFn progress;
};

struct BalanceStats {
  std::size_t splits = 0;        ///< leaves split by balancing
  std::size_t nodes_before = 0;  ///< node count before
  std::size_t nodes_after = 0;   ///< node count after
};

/// Refines t until it is 2:1 balanced for params.kind. Idempotent: a balanced tree is unchanged.
template <int Dim>
TREEMESH_API BalanceStats balance(Orthtree<Dim>& t, const BalanceParams& params = {});

}  // namespace treemesh::tree
