#pragma once
/// @file neighbour.h
/// Neighbour finding: the lecture's NordNachbar (seed "Suche im Quadtree"; de Berg Thm 14.3),
/// generalised from "north" to every direction delta of direction.h: faces, edges and corners.
///
/// neighbour(v, delta) returns the deepest node v' no deeper than v whose cell is the delta
/// neighbour of v's cell (equal size when v' is as deep as v, else a larger leaf containing that
/// region), or nothing when the region lies outside the root. Recursion, as in the lecture:
///   - v is the root: nothing;
///   - delta' := the components of delta that leave the parent's cell (bit of v's slot on that
///     axis already on the delta side); if delta' is zero the answer is the sibling
///     child(parent, slot XOR mask(delta));
///   - else mu := neighbour(parent, delta'); if mu is nothing or a leaf, return mu; otherwise
///     return child(mu, slot XOR mask(delta)).
/// mask(delta) has bit a set where delta[a] != 0. Time O(d + 1) for a tree of depth d.

#include <optional>

#include "treemesh/core/export.h"
#include "treemesh/tree/direction.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

template <int Dim>
TREEMESH_API std::optional<NodeId> neighbour(const Orthtree<Dim>& t, NodeId v,
                                             const Direction<Dim>& delta);

/// The face neighbour across the low (side -1) or high (side +1) face of axis `axis`; in 2D,
/// (axis 1, side +1) is the lecture's NordNachbar.
template <int Dim>
std::optional<NodeId> face_neighbour(const Orthtree<Dim>& t, NodeId v, int axis, int side) {
  return neighbour<Dim>(t, v, face_direction<Dim>(axis, side));
}

}  // namespace treemesh::tree
