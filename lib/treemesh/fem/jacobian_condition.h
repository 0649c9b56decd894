#pragma once
/// @file jacobian_condition.h
/// The condition number of an element's Jacobian, the shape measure that governs the element
/// stiffness matrix: kappa = ||A||_F ||A^-1||_F / Dim with A = J W^-1, where J maps the
/// reference simplex onto the element and W maps it onto the regular simplex (unit edges). kappa
/// is 1 exactly for the equilateral triangle / regular tetrahedron, grows without bound as the
/// element degenerates, and is invariant under translation, rotation and scaling (Knupp,
/// "Achieving finite element mesh quality via optimization of the Jacobian matrix norm and
/// associated quantities", 2000; the inverse of Verdict's "condition" reciprocal).

#include <array>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

/// kappa of the simplex with corners `p` (cell vertex order); +infinity when its measure is
/// <= 0 (inverted or degenerate). O(1).
template <int Dim>
TREEMESH_API double jacobian_condition(const std::array<Vec<Dim>, Dim + 1>& p);

/// kappa of every cell of `m` (#C, cell order). Precondition: cells name existing vertices.
/// O(#C).
template <int Dim>
TREEMESH_API std::vector<double> jacobian_conditions(const mesh::SimplexMesh<Dim>& m);

}  // namespace treemesh::fem
