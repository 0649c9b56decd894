#pragma once
/// @file direction.h
/// Contact directions between cells, and the balance kinds defined by them.
///
/// A direction is a vector delta in {-1, 0, +1}^Dim, not all zero: the neighbour of a cell in
/// direction delta is the cell of the same size translated by delta * side. The number of nonzero
/// components is the co-dimension of the contact: 1 = a face (a side in 2D), 2 = an edge (3D) or a
/// corner (2D), 3 = a corner (3D). There are 3^Dim - 1 directions: 8 in 2D, 26 in 3D.
///
///   2D, delta = (dx, dy):      (-1, 1) ( 0, 1) ( 1, 1)
///                              (-1, 0)  cell   ( 1, 0)
///                              (-1,-1) ( 0,-1) ( 1,-1)

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "treemesh/core/export.h"

namespace treemesh::tree {

template <int Dim>
using Direction = std::array<std::int8_t, Dim>;

/// Which neighbours a 2:1 balance constrains.
enum class BalanceKind {
  face,       ///< cells sharing a (Dim-1)-face: the lecture's definition ("benachbarte Quadrate")
  face_edge,  ///< faces and edges (3D; needed by the graded BCC lattice). In 2D a cell's edges
              ///< are its faces, so this equals `face`.
  corner,     ///< every contact, corners included ("strong" balance)
};

/// Number of nonzero components of d (the contact's co-dimension).
template <int Dim>
int codimension(const Direction<Dim>& d) {
  int c = 0;
  for (auto v : d) c += v != 0;
  return c;
}

/// Largest co-dimension constrained by a balance kind.
template <int Dim>
constexpr int max_codimension(BalanceKind k) {
  switch (k) {
    case BalanceKind::face: return 1;
    case BalanceKind::face_edge: return Dim == 2 ? 1 : 2;
    case BalanceKind::corner: return Dim;
  }
  return Dim;
}

/// All directions of co-dimension 1..max_codim, faces first.
template <int Dim>
std::vector<Direction<Dim>> directions(int max_codim = Dim) {
  std::vector<Direction<Dim>> out;
  for (int c = 1; c <= max_codim; ++c) {
    int total = 1;
    for (int a = 0; a < Dim; ++a) total *= 3;
    for (int code = 0; code < total; ++code) {
      Direction<Dim> d{};
      int x = code;
      for (int a = 0; a < Dim; ++a, x /= 3) d[a] = static_cast<std::int8_t>(x % 3 - 1);
      if (codimension<Dim>(d) == c) out.push_back(d);
    }
  }
  return out;
}

/// The directions a balance kind constrains.
template <int Dim>
std::vector<Direction<Dim>> directions(BalanceKind k) {
  return directions<Dim>(max_codimension<Dim>(k));
}

/// The face direction along axis a: side -1 (low) or +1 (high).
template <int Dim>
Direction<Dim> face_direction(int axis, int side) {
  Direction<Dim> d{};
  d[axis] = static_cast<std::int8_t>(side < 0 ? -1 : 1);
  return d;
}

/// "face", "face_edge", "corner".
TREEMESH_API std::string_view to_string(BalanceKind k);
/// Parses the names of to_string; throws ParameterError naming the bad value otherwise.
TREEMESH_API BalanceKind parse_balance_kind(std::string_view s);

}  // namespace treemesh::tree
