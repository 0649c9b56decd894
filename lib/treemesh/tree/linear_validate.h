#pragma once
/// @file linear_validate.h
/// Validators of the linear tree (linear_octree.h), written without its construction code: the
/// leaf invariants, and the comparison with the lecture's pointer tree (orthtree.h).

#include <span>

#include "treemesh/core/export.h"
#include "treemesh/tree/linear_octree.h"
#include "treemesh/tree/orthtree.h"
#include "treemesh/tree/validate.h"

namespace treemesh::tree {

/// Checks that the leaves are aligned cells in strictly increasing Morton order that partition
/// the root (each leaf's key range starts where the previous one ends), that levels respect
/// max_depth, that every point of `points` (the build's input) is listed exactly once, in a leaf
/// whose cell holds it under the tie rule (double comparisons with the cell's planes), that a
/// leaf holds at most `capacity` points unless it is at max_depth, and that the parent cell of
/// every leaf holds more than `capacity` points. These conditions determine the lecture's tree
/// uniquely, so a tree that passes is the pointer tree's. O(leaves log leaves + points).
template <int Dim>
TREEMESH_API Validation is_valid(const LinearOrthtree<Dim>& t, std::span<const Vec<Dim>> points);

/// Compares the linear tree with a pointer tree leaf by leaf in depth-first order: the same
/// root cube, capacity and max depth, and for every leaf the same level, integer cell and set of
/// point ids. O(leaves + points log k).
template <int Dim>
TREEMESH_API Validation same_leaves(const LinearOrthtree<Dim>& linear, const Orthtree<Dim>& tree);

/// Checks 2:1 balance of the given kind (direction.h) without the balance code: the leaves
/// must partition the root in Morton order (as in is_valid), and for each leaf A of level l and
/// each constrained direction, the leaf holding the lowest corner of the same-size cell across
/// that direction (found by binary search over the anchors) must be of level l - 1 or deeper.
/// A leaf two or more levels coarser than a leaf B that it touches is found from B this way.
/// O(leaves * directions * log leaves).
template <int Dim>
TREEMESH_API Validation is_balanced(const LinearOrthtree<Dim>& t, BalanceKind kind);

}  // namespace treemesh::tree
