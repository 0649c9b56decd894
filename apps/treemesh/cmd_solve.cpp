// `treemesh solve MESH [--problem sine|linear|quadratic|corner] [-o OUT.vtu] [--order 1|2]
// [--tol T] [--preconditioner ic|diagonal] [--condition] [--p2-mesh FILE] [--json [FILE]]`: a
// manufactured Poisson problem solved with P1/P2 elements on any mesh io::read_mesh reads
// (fem/poisson.h), its L2 / H1 errors against the exact solution, and the solution, exact
// solution and error as PointData in a .vtu for ParaView.
// `treemesh solve MESH --dirichlet GROUP=VALUE ...`: Laplace's equation with constant values on
// named boundary groups and zero flux elsewhere (fem/dirichlet_groups.h); u as PointData.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "cli_support.h"
#include "commands.h"
#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/fem/error_norms.h"
#include "treemesh/fem/jacobian_condition.h"
#include "treemesh/fem/manufactured.h"
#include "treemesh/fem/poisson.h"
#include "treemesh/fem/stiffness_condition.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/quadratic_mesh_writer.h"
#include "treemesh/io/solution_writer.h"

namespace treemesh::cli {

namespace {

struct SolveOptions {
  std::string input, output, problem = "sine", json, preconditioner = "ic", p2_mesh;
  int order = 1;
  double tol = 1e-10;
  int max_iterations = 0;
  bool condition = false, quiet = false;
  std::vector<std::string> dirichlet;  ///< GROUP=VALUE
};

fem::PoissonParams poisson_params(const SolveOptions& o) {
  fem::PoissonParams pp;
  pp.order = o.order;
  pp.tolerance = o.tol;
  pp.max_iterations = o.max_iterations;
  pp.preconditioner = o.preconditioner == "ic" ? fem::Preconditioner::kIncompleteCholesky
                                               : fem::Preconditioner::kDiagonal;
  return pp;
}

int cg_verdict(bool converged, double residual, int iterations) {
  if (converged) return kOk;
  std::fprintf(stderr, "treemesh: error: CG did not converge: residual %.3g after %d iterations\n",
               residual, iterations);
  return kCheckFailed;
}

/// The head of the JSON of both kinds of solve: the run and the sizes.
template <int Dim, typename Solution>
Json solve_json(const SolveOptions& o, const std::string& problem, const mesh::SimplexMesh<Dim>& m,
                const Solution& s) {
  Json j;
  j.add("command", "solve")
      .add("input", o.input)
      .add("dim", Dim)
      .add("problem", problem)
      .add("order", o.order)
      .add("vertices", m.vertices.size())
      .add("cells", m.cells.size())
      .add("dofs", s.dofs.size())
      .add("unknowns", s.unknowns);
  return j;
}

/// The marker of GROUP in `m`: a name of marker_names, or a marker number some facet has.
template <int Dim>
int group_marker(const mesh::SimplexMesh<Dim>& m, const std::string& group,
                 const std::string& input) {
  for (const auto& [k, name] : m.marker_names)
    if (name == group) return k;
  int k = 0;
  const auto r = std::from_chars(group.data(), group.data() + group.size(), k);
  if (r.ec == std::errc() && r.ptr == group.data() + group.size() &&
      std::find(m.boundary_marker.begin(), m.boundary_marker.end(), k) != m.boundary_marker.end())
    return k;
  std::set<int> markers(m.boundary_marker.begin(), m.boundary_marker.end());
  std::string names;
  for (const int mk : markers) names += (names.empty() ? "" : ", ") + mesh::marker_name(m, mk);
  throw ParameterError("--dirichlet: " + input + " has no boundary group '" + group + "'" +
                       (names.empty() ? std::string(" (it has no boundary facets)")
                                      : " (its groups: " + names + ")"));
}

/// --dirichlet GROUP=VALUE ...: Laplace's equation with u = VALUE on each group, zero flux on
/// the rest of the boundary (fem/dirichlet_groups.h); u as PointData.
template <int Dim>
int run_group_solve(const SolveOptions& o) {
  if (!o.output.empty()) check_output_directory(o.output);
  Stopwatch total;
  const mesh::SimplexMesh<Dim> m = io::read_mesh<Dim>(o.input);
  fem::PoissonProblem<Dim> problem;
  problem.f = [](const Vec<Dim>&) { return 0.0; };
  std::vector<std::pair<std::string, int>> groups;
  for (const auto& spec : o.dirichlet) {
    const auto eq = spec.rfind('=');
    double v = 0;
    const char* end = spec.data() + spec.size();
    if (eq == std::string::npos || eq == 0 ||
        std::from_chars(spec.data() + eq + 1, end, v).ptr != end || !std::isfinite(v))
      throw ParameterError("--dirichlet " + spec + ": expected GROUP=VALUE, e.g. inlet=1");
    const std::string name = spec.substr(0, eq);
    const int k = group_marker(m, name, o.input);
    if (problem.dirichlet_groups.count(k))
      throw ParameterError("--dirichlet: group '" + name + "' given twice");
    problem.dirichlet_groups[k] = v;
    groups.push_back({name, k});
  }
  const auto s = fem::solve_poisson<Dim>(m, problem, poisson_params(o));
  const auto [lo, hi] = std::minmax_element(s.u.begin(), s.u.end());
  if (!o.output.empty()) io::write_solution_vtu<Dim>(m, s.dofs, {{"u", s.u}}, o.output);
  if (!o.quiet && o.json != "-") {
    std::printf("treemesh solve: %s (%dD, %zu vertices, %zu %s), Laplace, P%d\n", o.input.c_str(),
                Dim, m.vertices.size(), m.cells.size(), Dim == 2 ? "triangles" : "tetrahedra",
                o.order);
    for (const auto& [name, k] : groups)
      std::printf("  u = %s on %s (%zu dofs)\n",
                  number_string(problem.dirichlet_groups.at(k)).c_str(), name.c_str(),
                  s.group_dofs.at(k));
    std::printf("  zero flux on the rest of the boundary\n");
    std::printf("  dofs %zu (%zu unknowns), CG: %d iterations, residual %.3g%s\n", s.dofs.size(),
                s.unknowns, s.iterations, s.residual, s.converged ? "" : "  NOT CONVERGED");
    std::printf("  u in [%.6g, %.6g]; %.3f s%s%s\n", *lo, *hi, total.seconds(),
                o.output.empty() ? "" : " -> ", o.output.c_str());
  }
  if (!o.json.empty()) {
    Json d;
    for (const auto& [name, k] : groups) {
      Json g;
      g.add("marker", k)
          .add("value", problem.dirichlet_groups.at(k))
          .add("dofs", s.group_dofs.at(k));
      d.add(name, g);
    }
    Json j = solve_json<Dim>(o, "laplace", m, s);
    j.add("iterations", s.iterations)
        .add("residual", s.residual)
        .add("converged", s.converged)
        .add("dirichlet", d)
        .add("u_min", *lo)
        .add("u_max", *hi)
        .add("seconds", total.seconds());
    if (!o.output.empty()) j.add("output", o.output);
    emit_json(o.json, j);
  }
  return cg_verdict(s.converged, s.residual, s.iterations);
}

/// Max, mean and 99th percentile of the Jacobian condition numbers.
Json jacobian_json(std::vector<double> k, double& max_out) {
  std::sort(k.begin(), k.end());
  const double mean = std::accumulate(k.begin(), k.end(), 0.0) / static_cast<double>(k.size());
  max_out = k.back();
  Json j;
  j.add("max", k.back())
      .add("mean", mean)
      .add("p99", k[std::min(k.size() - 1, static_cast<std::size_t>(0.99 * k.size()))]);
  return j;
}

template <int Dim>
int run_solve(const SolveOptions& o) {
  const auto problem = fem::manufactured_problem<Dim>(o.problem);  // ParameterError first
  if (!o.p2_mesh.empty() && o.order != 2) throw ParameterError("--p2-mesh needs --order 2");
  for (const auto* out : {&o.output, &o.p2_mesh})
    if (!out->empty()) check_output_directory(*out);
  Stopwatch total;
  const mesh::SimplexMesh<Dim> m = io::read_mesh<Dim>(o.input);
  const double read_s = total.seconds();
  const auto s = fem::solve_poisson<Dim>(m, {problem.f, problem.u, {}}, poisson_params(o));
  Stopwatch err_sw;
  const fem::ErrorNorms e = fem::error_norms<Dim>(m, s.dofs, s.u, problem.u, problem.grad_u);
  const double error_s = err_sw.seconds();

  double kappa_max = 0;
  const Json jac = jacobian_json(fem::jacobian_conditions(m), kappa_max);
  fem::StiffnessCondition sc;
  double condition_s = 0;
  if (o.condition) {
    Stopwatch csw;
    sc = fem::stiffness_condition<Dim>(m);
    condition_s = csw.seconds();
  }

  double write_s = 0;
  if (!o.output.empty()) {
    Stopwatch wsw;
    std::vector<double> exact(s.dofs.size()), error(s.dofs.size());
    for (std::size_t i = 0; i < s.dofs.size(); ++i) {
      exact[i] = problem.u(s.dofs.points[i]);
      error[i] = s.u[i] - exact[i];
    }
    io::write_solution_vtu<Dim>(m, s.dofs, {{"u", s.u}, {"u_exact", exact}, {"error", error}},
                                o.output);
    write_s = wsw.seconds();
  }
  if (!o.p2_mesh.empty()) io::write_quadratic_mesh<Dim>(m, s.dofs, o.p2_mesh);

  const bool to_stdout_json = o.json == "-";
  if (!o.quiet && !to_stdout_json) {
    std::printf("treemesh solve: %s (%dD, %zu vertices, %zu %s), problem %s, P%d\n",
                o.input.c_str(), Dim, m.vertices.size(), m.cells.size(),
                Dim == 2 ? "triangles" : "tetrahedra", o.problem.c_str(), o.order);
    std::printf("  dofs %zu (%zu unknowns, %zu nonzeros)\n", s.dofs.size(), s.unknowns, s.nonzeros);
    std::printf("  CG (%s, tol %g): %d iterations, residual %.3g%s\n",
                o.preconditioner == "ic" ? "incomplete Cholesky" : "diagonal", o.tol, s.iterations,
                s.residual, s.converged ? "" : "  NOT CONVERGED");
    std::printf("  L2 error %.6e (relative %.3e)  H1 seminorm error %.6e (relative %.3e)\n", e.l2,
                e.l2 / e.l2_exact, e.h1_semi, e.h1_semi / e.h1_exact);
    std::printf("  max nodal error %.3e\n", e.max_nodal);
    std::printf("  Jacobian condition max %.4g\n", kappa_max);
    if (o.condition)
      std::printf("  stiffness condition %.4g (lambda %.4g .. %.4g), Jacobi-scaled %.4g\n",
                  sc.condition, sc.lambda_min, sc.lambda_max, sc.scaled_condition);
    std::printf(
        "  read %.3f s, assemble %.3f s, preconditioner %.3f s, CG %.3f s, errors %.3f s"
        "%s",
        read_s, s.assemble_s, s.precondition_s, s.solve_s, error_s, o.output.empty() ? "\n" : "");
    if (!o.output.empty()) std::printf(", write %.3f s -> %s\n", write_s, o.output.c_str());
  }
  if (!o.json.empty()) {
    Json t;
    t.add("read", read_s)
        .add("assemble", s.assemble_s)
        .add("precondition", s.precondition_s)
        .add("cg", s.solve_s)
        .add("errors", error_s)
        .add("write", write_s)
        .add("condition", condition_s)
        .add("total", total.seconds());
    Json j = solve_json<Dim>(o, o.problem, m, s);
    j.add("nonzeros", s.nonzeros)
        .add("preconditioner", o.preconditioner)
        .add("tolerance", o.tol)
        .add("iterations", s.iterations)
        .add("residual", s.residual)
        .add("converged", s.converged)
        .add("l2_error", e.l2)
        .add("h1_error", e.h1_semi)
        .add("l2_norm", e.l2_exact)
        .add("h1_norm", e.h1_exact)
        .add("max_nodal_error", e.max_nodal)
        .add("jacobian_condition", jac);
    if (o.condition) {
      Json c;
      c.add("lambda_min", sc.lambda_min)
          .add("lambda_max", sc.lambda_max)
          .add("condition", sc.condition)
          .add("scaled_condition", sc.scaled_condition);
      j.add("stiffness", c);
    }
    if (!o.output.empty()) j.add("output", o.output);
    j.add("seconds", t);
    emit_json(o.json, j);
  }
  return cg_verdict(s.converged, s.residual, s.iterations);
}

}  // namespace

std::function<int()> add_solve_command(CLI::App& app) {
  auto o = std::make_shared<SolveOptions>();
  CLI::App* c = app.add_subcommand(
      "solve", "Solve a manufactured Poisson problem with P1/P2 elements on a mesh; errors, .vtu");
  c->add_option("MESH", o->input, "mesh: .vtu .msh (4.1/2.2 ASCII) .node/.ele .mesh")->required();
  auto* problem =
      c->add_option("--problem", o->problem,
                    "exact solution: sine (sin(pi x) sin(pi y) [sin(pi z)]), linear (patch test), "
                    "quadratic, corner (L-shape singularity r^(2/3) sin(2 theta/3))")
          ->capture_default_str();
  c->add_option("-o,--output", o->output, "write u, u_exact and error as PointData to this .vtu");
  c->add_option("--p2-mesh", o->p2_mesh,
                "with --order 2: also write the 6-node / 10-node mesh (.vtu, .msh, 2D .node)");
  c->add_option("--order", o->order, "element order: 1 (P1) or 2 (P2)")
      ->capture_default_str()
      ->check(CLI::IsMember({1, 2}));
  c->add_option("--tol", o->tol, "CG relative residual tolerance, in (0, 1)")
      ->capture_default_str()
      ->check(number_in(1e-300, 0.999999));
  c->add_option("--max-iterations", o->max_iterations, "CG iteration limit (0: 2 x unknowns + 100)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--preconditioner", o->preconditioner, "ic (incomplete Cholesky) or diagonal")
      ->capture_default_str()
      ->check(CLI::IsMember({"ic", "diagonal"}));
  c->add_flag("--condition", o->condition,
              "also estimate the condition number of the P1 stiffness matrix");
  c->add_option("--json", o->json, "write the results as JSON to this file ('-': stdout only)")
      ->expected(0, 1)
      ->default_str("-");
  c->add_option("--dirichlet", o->dirichlet,
                "GROUP=VALUE (repeatable): solve Laplace's equation with u = VALUE on the "
                "boundary group GROUP (a name, e.g. a .msh physical name, or a marker number) "
                "and zero flux on the rest of the boundary, instead of --problem")
      ->excludes(problem);
  c->add_flag("-q,--quiet", o->quiet, "no summary");
  return [o]() {
    const bool groups = !o->dirichlet.empty();
    if (groups && o->condition) throw ParameterError("--condition does not apply with --dirichlet");
    if (groups && !o->p2_mesh.empty())
      throw ParameterError("--p2-mesh does not apply with --dirichlet");
    if (io::mesh_file_dimension(o->input) == 2)
      return groups ? run_group_solve<2>(*o) : run_solve<2>(*o);
    return groups ? run_group_solve<3>(*o) : run_solve<3>(*o);
  };
}

}  // namespace treemesh::cli
