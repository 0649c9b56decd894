#pragma once
/// @file manufactured.h
/// Manufactured solutions of -Laplace(u) = f: an exact u with its gradient and the f and
/// Dirichlet data that go with it, for convergence studies and patch tests.
///
/// | name      | u                                                   | f                     |
/// |-----------|-----------------------------------------------------|-----------------------|
/// | sine      | sin(pi x) sin(pi y) [sin(pi z)]                     | Dim pi^2 u            |
/// | linear    | 1 + x - 2 y [+ 3 z]                                 | 0                     |
/// | quadratic | x^2 + x y - 2 y^2 [+ z^2 - y z] + x                 | 2 (2D), 0 (3D)        |
/// | corner    | r^(2/3) sin(2 theta / 3), theta = atan2(y, x) in [0, 2 pi) | 0              |
///
/// `linear` is reproduced exactly by P1 and P2 (the patch test); `quadratic` by P2. `corner` is
/// the singular solution of the L-shaped domain [-1, 1]^2 minus [0, 1] x [-1, 0] (re-entrant
/// corner at the origin; u = 0 on the two edges that meet there; in 3D it does not depend on z):
/// u is in H^(1 + 2/3 - eps) only, so uniform meshes converge at rate 2/3 in H1 and 4/3 in L2,
/// and graded meshes recover the smooth rates against the element count.

#include <functional>
#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"

namespace treemesh::fem {

template <int Dim>
struct ManufacturedProblem {
  std::string name;
  std::function<double(const Vec<Dim>&)> u;          ///< exact solution (= Dirichlet data)
  std::function<Vec<Dim>(const Vec<Dim>&)> grad_u;    ///< its gradient
  std::function<double(const Vec<Dim>&)> f;           ///< right-hand side -Laplace(u)
};

/// The names accepted by `manufactured_problem`, in table order.
TREEMESH_API std::vector<std::string> manufactured_problem_names();

/// The problem called `name` (table above). @throws ParameterError for another name, listing
/// the known ones. O(1).
template <int Dim>
TREEMESH_API ManufacturedProblem<Dim> manufactured_problem(const std::string& name);

}  // namespace treemesh::fem
