// Cell-by-cell assembly of the Dirichlet-reduced Poisson system (assembly.h). The Dirichlet
// columns move to the right-hand side during the loop, so only K_II is ever built (from
// triplets; Eigen sums the duplicates and compresses).
#include "treemesh/fem/assembly.h"

#include <Eigen/SparseCore>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/fem/lagrange_element.h"
#include "treemesh/fem/quadrature.h"

namespace treemesh::fem {

template <int Dim>
SparseSystem assemble_poisson(const mesh::SimplexMesh<Dim>& m, const DofMap<Dim>& d,
                              const std::function<double(const Vec<Dim>&)>& f,
                              const std::function<double(const Vec<Dim>&)>& g,
                              const std::vector<double>* g_values) {
  const int order = d.order, n = d.per_cell;
  SparseSystem s;
  const std::size_t nnz_bound = m.cells.size() * static_cast<std::size_t>(n * n);
  if (d.size() >= 0x7fffffffu || nnz_bound >= 0x7fffffffu)
    throw InputError("the mesh is too large for the solver (" + std::to_string(d.size()) +
                     " dofs, up to " + std::to_string(nnz_bound) + " matrix entries)");
  s.unknown.assign(d.size(), -1);
  s.dirichlet.assign(d.size(), 0.0);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!d.on_boundary[i])
      s.unknown[i] = static_cast<int>(s.unknowns++);
    else if (g_values)
      s.dirichlet[i] = (*g_values)[i];
    else if (g)
      s.dirichlet[i] = g(d.points[i]);
  }
  s.rhs.assign(s.unknowns, 0.0);

  const auto stiff_rule = simplex_quadrature<Dim>(2 * (order - 1));
  const auto load_rule = simplex_quadrature<Dim>(2 * order);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(m.cells.size() * static_cast<std::size_t>(n * n));
  std::vector<double> K(static_cast<std::size_t>(n * n));
  double phi[local_dof_count<Dim>(2)];
  Vec<Dim> dphi[local_dof_count<Dim>(2)];
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto p = cell_corners(m, c);
    const auto geo = element_geometry<Dim>(p);
    element_stiffness<Dim>(order, geo, stiff_rule, K.data());
    const std::uint32_t* dofs = &d.cell_dofs[c * static_cast<std::size_t>(n)];
    if (f)
      for (std::size_t q = 0; q < load_rule.weights.size(); ++q) {
        lagrange_basis<Dim>(order, load_rule.barycentric[q], geo, phi, dphi);
        const double fw = f(physical_point<Dim>(p, load_rule.barycentric[q])) *
                          load_rule.weights[q] * geo.measure;
        for (int i = 0; i < n; ++i)
          if (const int I = s.unknown[dofs[i]]; I >= 0)
            s.rhs[static_cast<std::size_t>(I)] += fw * phi[i];
      }
    for (int i = 0; i < n; ++i) {
      const int I = s.unknown[dofs[i]];
      if (I < 0) continue;
      for (int j = 0; j < n; ++j) {
        const double k = K[static_cast<std::size_t>(i * n + j)];
        const int J = s.unknown[dofs[j]];
        if (J >= 0)
          triplets.emplace_back(I, J, k);
        else
          s.rhs[static_cast<std::size_t>(I)] -= k * s.dirichlet[dofs[j]];
      }
    }
  }
  const auto nu = static_cast<int>(s.unknowns);
  Eigen::SparseMatrix<double, Eigen::RowMajor> A(nu, nu);
  A.setFromTriplets(triplets.begin(), triplets.end());
  A.makeCompressed();
  s.row_start.assign(A.outerIndexPtr(), A.outerIndexPtr() + nu + 1);
  s.cols.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  s.values.assign(A.valuePtr(), A.valuePtr() + A.nonZeros());
  return s;
}

template SparseSystem assemble_poisson<2>(const mesh::SimplexMesh<2>&, const DofMap<2>&,
                                          const std::function<double(const Vec<2>&)>&,
                                          const std::function<double(const Vec<2>&)>&,
                                          const std::vector<double>*);
template SparseSystem assemble_poisson<3>(const mesh::SimplexMesh<3>&, const DofMap<3>&,
                                          const std::function<double(const Vec<3>&)>&,
                                          const std::function<double(const Vec<3>&)>&,
                                          const std::vector<double>*);

}  // namespace treemesh::fem
