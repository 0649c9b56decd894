// fem/curved_boundary.h: the boundary midpoints of a 10-node mesh of a sphere go onto the input
// surface; every tet stays valid (relative Jacobian >= the bound at its nodes, and a positive
// curved volume by quadrature); the curved mesh's volume is closer to the enclosed volume than
// the straight one's.
#include <gtest/gtest.h>

#include <cmath>

#include "treemesh/core/error.h"
#include "treemesh/fem/curved_boundary.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/fem/lagrange_element.h"
#include "treemesh/fem/quadrature.h"
#include "treemesh/mesh3d/mesh3d.h"

namespace treemesh::fem {
namespace {

/// A latitude-longitude sphere of radius 1, outward (n rings, 2n segments).
mesh::TriangleSurface uv_sphere(int n) {
  const double pi = std::acos(-1.0);
  mesh::TriangleSurface s;
  s.vertices.push_back({0, 0, 1});
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double t = pi * i / n, p = pi * j / n;
      s.vertices.push_back({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  s.vertices.push_back({0, 0, -1});
  const auto at = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * 2 * n + (j % (2 * n))); };
  const auto south = std::uint32_t(s.vertices.size() - 1);
  for (int j = 0; j < 2 * n; ++j) {
    s.triangles.push_back({0, at(1, j), at(1, j + 1)});
    for (int i = 1; i + 1 < n; ++i) {
      s.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    s.triangles.push_back({at(n - 1, j), south, at(n - 1, j + 1)});
  }
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

double polyhedron_volume(const mesh::TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) v += mesh::volume6({0, 0, 0}, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]) / 6;
  return v;
}

/// Volume of the 10-node mesh: the integral of det J over every tet (det J has degree 3).
double curved_volume(const DofMap<3>& d, const mesh::TetMesh& m, double* min_cell) {
  const auto rule = simplex_quadrature<3>(3);
  double total = 0;
  *min_cell = 1e300;
  double values[10];
  Vec<3> grads[10];
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto g = element_geometry<3>(cell_corners(m, c));
    double v = 0;
    for (std::size_t q = 0; q < rule.weights.size(); ++q) {
      lagrange_basis<3>(2, rule.barycentric[q], g, values, grads);
      double J[3][3] = {};
      for (int k = 0; k < 10; ++k)
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s) J[r][s] += d.points[d.cell_dofs[c * 10 + k]][r] * grads[k][s];
      const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                         J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                         J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
      v += rule.weights[q] * det * g.measure;
    }
    *min_cell = std::min(*min_cell, v / g.measure);
    total += v;
  }
  return total;
}

TEST(FemCurvedBoundary, sphere_midpoints_on_the_surface_tets_valid_volume_closer) {
  const mesh::TriangleSurface s = uv_sphere(24);
  mesh::Mesh3dParams p;
  p.min_size = 0.125;
  mesh::Mesh3dStats ms;
  const mesh::TetMesh m = mesh::mesh_surface(s, p, &ms);
  DofMap<3> d = make_dof_map<3>(m, 2);
  double min_straight = 0, min_curved = 0;
  const double v_straight = curved_volume(d, m, &min_straight);
  const CurvedBoundaryStats st = curve_boundary_onto(d, m, s);
  const double v_curved = curved_volume(d, m, &min_curved);
  const double v_true = polyhedron_volume(s);
  EXPECT_NEAR(min_straight, 1.0, 1e-9);  // straight: det J = 1 everywhere
  EXPECT_GT(st.boundary_midpoints, 1000u);
  EXPECT_GT(double(st.moved), 0.9 * double(st.boundary_midpoints));
  EXPECT_EQ(st.moved + st.kept_straight, st.boundary_midpoints);
  EXPECT_GE(st.min_jacobian, 0.2);
  EXPECT_GT(min_curved, 0.0);               // every curved tet has positive volume
  EXPECT_LE(st.max_shift, ms.finest_side);  // the boundary was within a cell
  EXPECT_GT(st.max_shift, 0.0);
  // Moved midpoints lie on the sphere's polyhedron: inside the unit ball, outside the ball
  // of the facets' smallest distance from the centre.
  const double inner = std::cos(std::acos(-1.0) / 24);
  for (std::size_t i = m.vertices.size(); i < d.size(); ++i) {
    if (!d.on_boundary[i]) continue;
    const auto& q = d.points[i];
    const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    EXPECT_LE(r, 1.0 + 1e-12);
    if (r < inner * inner - 1e-9) ADD_FAILURE() << "midpoint " << i << " at radius " << r;
  }
  EXPECT_LT(std::fabs(v_curved - v_true), 0.5 * std::fabs(v_straight - v_true))
      << "straight " << v_straight << " curved " << v_curved << " true " << v_true;
  EXPECT_THROW(curve_boundary_onto(d, m, mesh::TriangleSurface{}), InputError);
  DofMap<3> p1 = make_dof_map<3>(m, 1);
  EXPECT_THROW(curve_boundary_onto(p1, m, s), ParameterError);
}

}  // namespace
}  // namespace treemesh::fem
