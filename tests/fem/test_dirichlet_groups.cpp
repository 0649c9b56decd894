// Dirichlet data per boundary group (fem/dirichlet_groups.h): Laplace's equation with u = 1 on
// one group, 0 on the opposite one and zero flux elsewhere has a linear solution, which P1 and P2
// reproduce to round-off on the square; on the rotated duct (meshes/duct.obj, groups inlet,
// outlet, wall) it does so only with the exact boundary, whose inlet and outlet are exactly flat
// and exactly tagged. Bad data is refused naming the group.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "fem/fem_meshes.h"
#include "support/paths.h"
#include "treemesh/core/error.h"
#include "treemesh/fem/dirichlet_groups.h"
#include "treemesh/fem/poisson.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"

namespace treemesh::fem {
namespace {

/// The unit square with its boundary facets marked 0 (x = 0), 1 (x = 1) and 2 (the rest).
mesh::TriMesh marked_square(double h) {
  mesh::TriMesh m = testing::square_mesh(h);
  for (std::size_t f = 0; f < m.boundary.size(); ++f) {
    const double x0 = m.vertices[m.boundary[f][0]][0], x1 = m.vertices[m.boundary[f][1]][0];
    m.boundary_marker[f] = x0 == 0 && x1 == 0 ? 0 : x0 == 1 && x1 == 1 ? 1 : 2;
  }
  m.marker_names = {{0, "left"}, {1, "right"}, {2, "wall"}};
  return m;
}

template <int Dim>
PoissonSolution<Dim> laplace(const mesh::SimplexMesh<Dim>& m, std::map<int, double> groups,
                             int order = 1) {
  PoissonProblem<Dim> p;
  p.f = [](const Vec<Dim>&) { return 0.0; };
  p.dirichlet_groups = std::move(groups);
  PoissonParams pp;
  pp.order = order;
  pp.tolerance = 1e-13;
  auto s = solve_poisson<Dim>(m, p, pp);
  EXPECT_TRUE(s.converged);
  return s;
}

TEST(FemDirichletGroups, p1_and_p2_reproduce_the_linear_flow_between_two_groups) {
  const mesh::TriMesh m = marked_square(0.125);
  for (int order : {1, 2}) {
    const auto s = laplace(m, {{0, 1.0}, {1, 0.0}}, order);
    double err = 0;
    for (std::size_t i = 0; i < s.dofs.size(); ++i)
      err = std::max(err, std::abs(s.u[i] - (1 - s.dofs.points[i][0])));
    EXPECT_LT(err, 1e-10) << "order " << order;
    // Only the two groups are Dirichlet: the wall's dofs off x = 0, 1 are unknowns.
    std::size_t fixed = 0;
    for (std::size_t i = 0; i < s.dofs.size(); ++i) {
      const double x = s.dofs.points[i][0];
      EXPECT_EQ(s.dofs.on_boundary[i] != 0, x == 0 || x == 1) << "dof " << i;
      fixed += s.dofs.on_boundary[i] != 0;
    }
    EXPECT_EQ(s.group_dofs.at(0) + s.group_dofs.at(1), fixed);
    EXPECT_EQ(s.unknowns, s.dofs.size() - fixed);
  }
}

TEST(FemDirichletGroups, one_group_alone_gives_the_constant) {
  const auto s = laplace(marked_square(0.25), {{2, 3.5}}, 2);
  for (double u : s.u) EXPECT_NEAR(u, 3.5, 1e-10);
}

TEST(FemDirichletGroups, refuses_conflicts_missing_groups_and_bad_values) {
  const mesh::TriMesh m = marked_square(0.25);
  DofMap<2> d = make_dof_map(m, 1);
  try {
    restrict_dirichlet_to_groups(m, d, {{0, 1.0}, {2, 0.0}});
    ADD_FAILURE() << "left and wall meet with different values";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("left (u = 1) and wall (u = 0) meet"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(restrict_dirichlet_to_groups(m, d, {{0, 1.0}, {2, 1.0}}));  // values agree
  try {
    restrict_dirichlet_to_groups(m, d, {{7, 1.0}});
    ADD_FAILURE() << "marker 7 has no facet";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("marker_7"), std::string::npos) << e.what();
  }
  EXPECT_THROW(restrict_dirichlet_to_groups(m, d, {}), ParameterError);
  EXPECT_THROW(restrict_dirichlet_to_groups(m, d, {{0, std::nan("")}}), ParameterError);
  mesh::TriMesh bare = m;
  bare.boundary.clear();
  bare.boundary_marker.clear();
  EXPECT_THROW(restrict_dirichlet_to_groups(bare, d, {{0, 1.0}}), InputError);
}

/// max |u - u_exact| for u = 1 on inlet, 0 on outlet of the rotated duct meshed in `mode`.
double duct_error(mesh::BoundaryMode mode) {
  const auto s =
      io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/duct.obj");
  mesh::Mesh3dParams p;
  p.min_size = 0.0625;
  p.boundary = mode;
  const mesh::TetMesh m = mesh::mesh_surface(s, p);
  EXPECT_EQ(m.marker_names.at(0), "inlet");
  EXPECT_EQ(m.marker_names.at(1), "outlet");
  const auto sol = laplace(m, {{0, 1.0}, {1, 0.0}});
  // The duct's axis: x rotated 30 degrees about z, then 20 about x (make-surface-meshes.py).
  const double az = 30 * std::numbers::pi / 180, ax = 20 * std::numbers::pi / 180;
  const Vec<3> axis{std::cos(az), std::sin(az) * std::cos(ax), std::sin(az) * std::sin(ax)};
  double err = 0;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& x = m.vertices[i];
    err = std::max(
        err, std::abs(sol.u[i] - (1 - (x[0] * axis[0] + x[1] * axis[1] + x[2] * axis[2]) / 2)));
  }
  return err;
}

TEST(FemDirichletGroups, the_rotated_duct_is_exact_only_with_the_exact_boundary) {
  EXPECT_LT(duct_error(mesh::BoundaryMode::exact), 1e-9);
  EXPECT_GT(duct_error(mesh::BoundaryMode::smooth), 1e-3);
}

}  // namespace
}  // namespace treemesh::fem
