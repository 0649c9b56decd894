#pragma once
/// @file octilinear.h
/// de Berg's exact setting (de Berg et al., Computational Geometry, ch. 14): a PSLG whose
/// vertices have integer coordinates and whose segments run at 0, 45, 90 or 135 degrees is
/// meshed with quadtree templates only, so every triangle is right isosceles and every angle is
/// exactly 45 or 90 degrees, and the mesh respects the input exactly.
///
///   root square [x0, x0 + 2^j] x [y0, y0 + 2^j] (x0, y0 the smallest coordinates)
///   split a cell of side h > 1 while its closed square meets an input vertex or segment, and
///     any cell while h exceeds the size bound at its centre
///   face balance; a leaf that a 45/135-degree segment crosses and that has a side midpoint is
///     split (and the tree rebalanced) until no such leaf is left
///   crossed leaves are cut along the segment's diagonal, every other leaf by its template
///     (quad_templates.h); keep the triangles whose centroid is in the domain (input_domain.h)
///
/// Why it respects the input: every cell touching a feature has side <= 1 (a power of two),
/// so every input vertex, an integer point, is a cell corner; an axis-parallel segment runs
/// along cell sides, a diagonal one through cells corner to corner (through their centres).
/// Crossed leaves have no side midpoints, so the diagonal cut is conforming.

#include <functional>

#include "treemesh/core/export.h"
#include "treemesh/geometry/pslg.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/pslg/input_domain.h"

namespace treemesh::mesh {

struct Mesh2dStats;

/// True when every vertex has integer coordinates of magnitude below 2^30 and every segment
/// is horizontal, vertical or at +-45 degrees (|dx| == |dy|). O(V + S).
TREEMESH_API bool is_octilinear_integer(const Pslg& p);

/// Meshes an octilinear integer PSLG as above. `size_bound` (may be empty) bounds the cell
/// side at a point (the 2D mesher's combination of max_size, size function and area bounds);
/// `max_size` is informational (part of size_bound).
/// Precondition: is_octilinear_integer(p) and check_pslg(p). Fills `stats` (leaves, kept
/// leaves, template triangles, depth, refine_s) when given.
/// @throws InputError when the domain is empty or a size bound needs more than 40 levels.
TREEMESH_API TriMesh mesh_octilinear(const Pslg& p, const InputDomain& domain, double max_size,
                                     const std::function<double(const Vec<2>&)>& size_bound,
                                     Mesh2dStats* stats);

}  // namespace treemesh::mesh
