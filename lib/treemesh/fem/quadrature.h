#pragma once
/// @file quadrature.h
/// Quadrature rules on simplices (triangle, tetrahedron) of any polynomial degree, for the
/// finite-element assembly and the error norms of the fem module.
///
/// The rules are collapsed Gauss-Legendre (Duffy / Stroud conical product) rules: the unit cube
/// [0,1]^Dim is mapped onto the reference simplex {x_k >= 0, sum x_k <= 1} by
///
///   x_1 = t_1,  x_2 = t_2 (1 - t_1),  x_3 = t_3 (1 - t_1)(1 - t_2)
///
/// with Jacobian prod_k (1 - t_k)^(Dim - k), and an n-point Gauss-Legendre rule is used in every
/// t_k. A polynomial of total degree p becomes one of degree at most p + Dim - 1 in each t_k, so
/// n = ceil((p + Dim) / 2) points per direction integrate it exactly (n^Dim points in all: not
/// the fewest possible, but every rule is derived, none is a table of constants).

#include <array>
#include <utility>
#include <vector>

#include "treemesh/core/export.h"

namespace treemesh::fem {

/// Points and weights of a rule on a simplex.
template <int Dim>
struct QuadratureRule {
  /// Barycentric coordinates (lambda_0, ..., lambda_Dim) of each point; lambda_0 = 1 - sum x_k,
  /// lambda_k = x_k for the reference coordinates x.
  std::vector<std::array<double, Dim + 1>> barycentric;
  /// One per point, positive, summing to 1: the integral of f over a simplex T is
  /// |T| * sum_q weights[q] f(x_q).
  std::vector<double> weights;
};

/// The n-point Gauss-Legendre rule on [0, 1]: (node, weight) pairs, nodes increasing, weights
/// summing to 1; exact for polynomials of degree <= 2n - 1. Nodes by Newton's iteration on the
/// Legendre polynomial P_n. @throws ParameterError unless 1 <= n <= 64. O(n^2).
TREEMESH_API std::vector<std::pair<double, double>> gauss_legendre(int n);

/// A rule on the Dim-simplex exact for polynomials of total degree <= `degree` (see the file
/// comment). @throws ParameterError unless 0 <= degree <= 40. O(n^Dim) points.
template <int Dim>
TREEMESH_API QuadratureRule<Dim> simplex_quadrature(int degree);

}  // namespace treemesh::fem
