#pragma once
/// @file lagrange_element.h
/// Lagrange finite elements of order 1 (P1) and 2 (P2) on straight-sided simplices: the
/// element geometry (measure, gradients of the barycentric coordinates), the basis functions in
/// barycentric form, and the element stiffness and mass matrices.
///
/// Local numbering (the VTK order of VTK_QUADRATIC_TRIANGLE (22) / VTK_QUADRATIC_TETRA (24)):
///
///   local dof   0 .. Dim       Dim + 1 + e, e = 0 ..
///   P1          the vertices   -
///   P2          the vertices   the edge midpoints, edges kEdges<Dim>[e]:
///                              2D (0,1) (1,2) (2,0)
///                              3D (0,1) (1,2) (2,0) (0,3) (1,3) (2,3)
///
/// Basis in barycentric coordinates lambda: P1 phi_i = lambda_i; P2 vertex phi_i =
/// lambda_i (2 lambda_i - 1), edge (i, j) phi = 4 lambda_i lambda_j.

#include <array>
#include <cstddef>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/fem/quadrature.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::fem {

/// Edges of the simplex as local vertex pairs, in the local order of the edge dofs.
template <int Dim>
inline constexpr std::array<std::array<int, 2>, Dim*(Dim + 1) / 2> kEdges = [] {
  if constexpr (Dim == 2)
    return std::array<std::array<int, 2>, 3>{{{0, 1}, {1, 2}, {2, 0}}};
  else
    return std::array<std::array<int, 2>, 6>{{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};
}();

/// Number of local dofs of a Lagrange element of `order` (1 or 2) on a Dim-simplex:
/// Dim + 1 for P1, (Dim + 1)(Dim + 2) / 2 for P2.
template <int Dim>
constexpr int local_dof_count(int order) {
  return order == 1 ? Dim + 1 : (Dim + 1) * (Dim + 2) / 2;
}

/// The corners of cell c of m, in the cell's vertex order (indices unchecked). O(1).
template <int Dim>
std::array<Vec<Dim>, Dim + 1> cell_corners(const mesh::SimplexMesh<Dim>& m, std::size_t c) {
  std::array<Vec<Dim>, Dim + 1> p;
  for (int i = 0; i <= Dim; ++i) p[i] = m.vertices[m.cells[c][i]];
  return p;
}

/// The point with barycentric coordinates `lambda` in the simplex with corners p. O(1).
template <int Dim>
Vec<Dim> physical_point(const std::array<Vec<Dim>, Dim + 1>& p,
                        const std::array<double, Dim + 1>& lambda) {
  Vec<Dim> x{};
  for (int k = 0; k <= Dim; ++k)
    for (int r = 0; r < Dim; ++r) x[r] += lambda[k] * p[k][r];
  return x;
}

/// Geometry of an affine simplex.
template <int Dim>
struct ElementGeometry {
  double measure = 0;  ///< signed area / volume: det[p1 - p0, ..., pDim - p0] / Dim!
  std::array<Vec<Dim>, Dim + 1> grad_lambda{};  ///< gradients of the barycentric coordinates
};

/// Geometry of the simplex with corners `p`. A cell with measure <= 0 (inverted or degenerate)
/// gets measure as computed and zero gradients: callers check `measure > 0` first. O(1).
template <int Dim>
TREEMESH_API ElementGeometry<Dim> element_geometry(const std::array<Vec<Dim>, Dim + 1>& p);

/// Values and physical gradients of the local basis of `order` at barycentric point `lambda`:
/// `values` and `grads` get local_dof_count<Dim>(order) entries. O(local dofs).
template <int Dim>
TREEMESH_API void lagrange_basis(int order, const std::array<double, Dim + 1>& lambda,
                                 const ElementGeometry<Dim>& g, double* values, Vec<Dim>* grads);

/// Element stiffness matrix K_ij = integral of grad phi_i . grad phi_j, row-major n x n
/// (n = local_dof_count<Dim>(order)), exact (quadrature of degree 2 (order - 1)).
/// @throws ParameterError unless order is 1 or 2. O(n^2).
template <int Dim>
TREEMESH_API std::vector<double> element_stiffness(int order, const ElementGeometry<Dim>& g);

/// The same into `K` (n * n doubles, overwritten) with a rule the caller holds (degree at least
/// 2 (order - 1)): the assembly loop's form, without allocations. Order unchecked. O(n^2 #rule).
template <int Dim>
TREEMESH_API void element_stiffness(int order, const ElementGeometry<Dim>& g,
                                    const QuadratureRule<Dim>& rule, double* K);

/// Element mass matrix M_ij = integral of phi_i phi_j, row-major n x n, exact (degree 2 order).
/// @throws ParameterError unless order is 1 or 2. O(n^2).
template <int Dim>
TREEMESH_API std::vector<double> element_mass(int order, const ElementGeometry<Dim>& g);

}  // namespace treemesh::fem
