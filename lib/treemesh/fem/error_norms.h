#pragma once
/// @file error_norms.h
/// Errors of a finite-element function against an exact solution: the L2 norm of u_h - u and
/// the H1 seminorm (L2 norm of grad u_h - grad u), integrated cell by cell with a simplex rule
/// (quadrature.h) of degree q = 2 order + 3 by default. Why that is enough for a smooth u: the
/// derivatives of e^2 (e = u_h - u) of order q + 1 are O(1) (products of derivatives of u), so the
/// rule's error is O(h^(q + 1)) = O(h^(2 order + 4)) per unit volume, two powers of h below the
/// ||e||^2 = O(h^(2 order + 2)) being measured (likewise one order lower for the gradient).

#include <functional>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

struct ErrorNorms {
  double l2 = 0;          ///< ||u_h - u||_L2
  double h1_semi = 0;     ///< |u_h - u|_H1 = ||grad(u_h - u)||_L2
  double max_nodal = 0;   ///< max over the dofs of |u_h - u|
  double l2_exact = 0;    ///< ||u||_L2 (for relative errors)
  double h1_exact = 0;    ///< |u|_H1
};

/// The errors of the function with dof values `uh` (one per dof of `dofs`, which was made from
/// `m`) against u with gradient grad_u. `degree` <= 0 picks 2 order + 3.
/// @throws ParameterError when uh has the wrong size or a function is missing. O(#C #rule).
template <int Dim>
TREEMESH_API ErrorNorms error_norms(const mesh::SimplexMesh<Dim>& m, const DofMap<Dim>& dofs,
                                    const std::vector<double>& uh,
                                    const std::function<double(const Vec<Dim>&)>& u,
                                    const std::function<Vec<Dim>(const Vec<Dim>&)>& grad_u,
                                    int degree = 0);

}  // namespace treemesh::fem
