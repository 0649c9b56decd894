#pragma once
/// @file coordinate_range.h
/// The range of coordinates the 3D mesher works in. Its predicates and lattice arithmetic
/// multiply up to three coordinate differences, so magnitudes above kMaxCoordinate overflow
/// doubles (CGAL's exact fallback then aborts on an infinite value), and a model whose extent is
/// below kMinRelativeExtent of its distance from the origin has too few significant digits left
/// for a lattice. Inputs outside are refused, naming the limit, instead of crashing or running
/// without end; scale or translate the model into the range.

#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"

namespace treemesh::mesh {

inline constexpr double kMaxCoordinate = 1e100;
inline constexpr double kMinRelativeExtent = 1e-10;

/// Checks the points `ids` of `points` (all of them when `ids` is null). `what` names them in
/// the message ("vertex", "point"). @throws InputError for a non-finite coordinate, a magnitude
/// above kMaxCoordinate (naming the point), or an extent below kMinRelativeExtent times the
/// largest magnitude. O(n).
TREEMESH_API void check_coordinate_range(const std::vector<Vec<3>>& points, const std::string& what,
                                         const std::vector<std::uint32_t>* ids = nullptr);

}  // namespace treemesh::mesh
