#pragma once
/// @file validate.h
/// Public validators of the tree's invariants, written independently of the code that
/// establishes them so that tests mean something.

#include <string>

#include "treemesh/core/export.h"
#include "treemesh/tree/direction.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

/// A validator's verdict: ok, or the first violation found, in words.
struct Validation {
  bool ok = true;
  std::string message;
  explicit operator bool() const { return ok; }
};

/// Checks that every internal node has 2^Dim children whose cells are its quadrants/octants (so
/// the leaves partition the root), that levels respect max_depth, that subtree counts add up,
/// that every live point is listed in exactly one leaf whose cell holds it under the tie rule, and
/// that every leaf holds at most `capacity` points unless it is at max_depth. O(nodes + points).
template <int Dim>
TREEMESH_API Validation is_valid(const Orthtree<Dim>& t);

/// Checks 2:1 balance of the given kind without the neighbour-finding code: for each leaf A at
/// level l and each constrained direction, the same-size cell across that direction is looked up
/// from the root by its integer coordinates; if it is an internal node with an internal child on
/// A's side, cells of level l + 2 touch A. O(leaves * directions * depth).
template <int Dim>
TREEMESH_API Validation is_balanced(const Orthtree<Dim>& t, BalanceKind kind);

}  // namespace treemesh::tree
