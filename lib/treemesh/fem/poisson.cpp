// The Poisson solve of poisson.h: assembly.h's reduced system, then Eigen's conjugate gradients
// with an incomplete-Cholesky or Jacobi preconditioner, from the zero initial guess.
#include "treemesh/fem/poisson.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <chrono>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/fem/assembly.h"
#include "treemesh/fem/dirichlet_groups.h"

namespace treemesh::fem {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Factors the preconditioner, runs CG and records the statistics in `s`.
template <typename Solver, typename Solution>
void run_cg(Solver& cg, const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
            const PoissonParams& p, Eigen::VectorXd& x, Solution& s) {
  const auto t0 = std::chrono::steady_clock::now();
  cg.setTolerance(p.tolerance);
  cg.setMaxIterations(p.max_iterations > 0 ? p.max_iterations
                                           : static_cast<int>(2 * A.rows() + 100));
  cg.compute(A);
  s.precondition_s = since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  x = cg.solve(b);
  s.solve_s = since(t1);
  s.iterations = static_cast<int>(cg.iterations());
  s.residual = cg.error();
  s.converged = cg.info() == Eigen::Success;
}

}  // namespace

template <int Dim>
PoissonSolution<Dim> solve_poisson(const mesh::SimplexMesh<Dim>& m,
                                   const PoissonProblem<Dim>& problem,
                                   const PoissonParams& params) {
  if (!(params.tolerance > 0 && params.tolerance < 1))
    throw ParameterError("CG tolerance " + std::to_string(params.tolerance) + " outside (0, 1)");
  const bool groups = !problem.dirichlet_groups.empty();
  if (!problem.f || (!problem.g && !groups))
    throw ParameterError("solve_poisson: f and g must be set");
  const auto t0 = std::chrono::steady_clock::now();
  PoissonSolution<Dim> s;
  s.dofs = make_dof_map(m, params.order);
  GroupDirichlet gd;
  if (groups) {
    gd = restrict_dirichlet_to_groups(m, s.dofs, problem.dirichlet_groups);
    s.group_dofs = gd.dofs;
  }
  const SparseSystem sys =
      assemble_poisson<Dim>(m, s.dofs, problem.f, problem.g, groups ? &gd.value : nullptr);
  s.unknowns = sys.unknowns;
  s.nonzeros = sys.values.size();
  const auto nu = static_cast<Eigen::Index>(sys.unknowns);
  // K_II is symmetric: its CSR arrays are also its CSC arrays.
  const Eigen::SparseMatrix<double> A = Eigen::Map<const Eigen::SparseMatrix<double>>(
      nu, nu, static_cast<Eigen::Index>(sys.values.size()), sys.row_start.data(), sys.cols.data(),
      sys.values.data());
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(sys.rhs.data(), nu);
  s.assemble_s = since(t0);

  s.u = sys.dirichlet;
  if (sys.unknowns == 0) {
    s.converged = true;
    return s;
  }
  Eigen::VectorXd x;
  using Matrix = Eigen::SparseMatrix<double>;
  if (params.preconditioner == Preconditioner::kIncompleteCholesky) {
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>>
        cg;
    run_cg(cg, A, b, params, x, s);
  } else {
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper> cg;
    run_cg(cg, A, b, params, x, s);
  }
  for (std::size_t i = 0; i < s.u.size(); ++i)
    if (sys.unknown[i] >= 0) s.u[i] = x[sys.unknown[i]];
  return s;
}

template PoissonSolution<2> solve_poisson<2>(const mesh::SimplexMesh<2>&, const PoissonProblem<2>&,
                                             const PoissonParams&);
template PoissonSolution<3> solve_poisson<3>(const mesh::SimplexMesh<3>&, const PoissonProblem<3>&,
                                             const PoissonParams&);

}  // namespace treemesh::fem
