// Conformity validators check/conformity.h): structured meshes that pass (triangulated squares,
// Kuhn-subdivided cubes, with boundaries derived geometrically here rather than by the code under
// test), and for every check a small hand-built mesh that fails it, with the message checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "treemesh/check/conformity.h"
#include "treemesh/core/threads.h"

namespace treemesh::mesh {
namespace {

using Tri = SimplexMesh<2>;
using Tet = SimplexMesh<3>;

void expect_ok(const Validation& v) { EXPECT_TRUE(v.ok) << v.message; }

/// Expects a failure whose message contains every word.
void expect_fail(const Validation& v, std::initializer_list<const char*> words) {
  EXPECT_FALSE(v.ok) << "the mesh passed";
  for (const char* w : words)
    EXPECT_NE(v.message.find(w), std::string::npos) << "'" << w << "' not in: " << v.message;
}

double det3(const Tet& m, const Tet::Cell& c) {
  const auto& a = m.vertices[c[0]];
  Vec<3> u, v, w;
  for (int k = 0; k < 3; ++k) {
    u[k] = m.vertices[c[1]][k] - a[k];
    v[k] = m.vertices[c[2]][k] - a[k];
    w[k] = m.vertices[c[3]][k] - a[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/// Adds the tetrahedron (a, b, c, d), swapping two vertices if needed to make it positive.
void add_tet(Tet& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d,
             int region = 0) {
  Tet::Cell t{a, b, c, d};
  if (det3(m, t) < 0) std::swap(t[0], t[1]);
  m.cells.push_back(t);
  m.cell_region.push_back(region);
}

/// The boundary of a tetrahedral mesh found by counting faces, each oriented so that the
/// remaining vertex of its tetrahedron lies behind it (outward normal), marker 1.
void derive_boundary(Tet& m) {
  std::map<std::array<std::uint32_t, 3>, std::vector<std::pair<std::size_t, int>>> faces;
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> f;
      int k = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) f[k++] = m.cells[c][i];
      std::sort(f.begin(), f.end());
      faces[f].push_back({c, skip});
    }
  m.boundary.clear();
  m.boundary_marker.clear();
  for (const auto& [f, users] : faces) {
    if (users.size() != 1) continue;
    Tet::Facet b = f;
    const Tet::Cell probe{b[0], b[1], b[2], m.cells[users[0].first][users[0].second]};
    if (det3(m, probe) > 0) std::swap(b[1], b[2]);  // the opposite vertex must lie behind
    m.boundary.push_back(b);
    m.boundary_marker.push_back(1);
  }
}

/// n x n squares on [0, 1]^2, each split into two counter-clockwise triangles, the boundary
/// edges counter-clockwise around the square with marker 1 (bottom) .. 4 (left).
Tri square_grid(int n) {
  Tri m;
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back({double(i) / n, double(j) / n});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.cells.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.cells.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.cell_region.insert(m.cell_region.end(), {i < n / 2 ? 0 : 1, i < n / 2 ? 0 : 1});
    }
  for (int i = 0; i < n; ++i) {
    m.boundary.push_back({id(i, 0), id(i + 1, 0)});
    m.boundary.push_back({id(n, i), id(n, i + 1)});
    m.boundary.push_back({id(i + 1, n), id(i, n)});
    m.boundary.push_back({id(0, i + 1), id(0, i)});
    m.boundary_marker.insert(m.boundary_marker.end(), {1, 2, 3, 4});
  }
  return m;
}

/// n^3 unit cubes scaled into [0, 1]^3, each split into the 6 Kuhn tetrahedra along its main
/// diagonal (conforming across cubes), with the derived boundary.
Tet kuhn_cubes(int n) {
  Tet m;
  auto id = [&](int i, int j, int k) {
    return static_cast<std::uint32_t>((k * (n + 1) + j) * (n + 1) + i);
  };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.push_back({double(i) / n, double(j) / n, double(k) / n});
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : kPerm) {
          std::array<int, 3> c{i, j, k};
          std::array<std::uint32_t, 4> t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          add_tet(m, t[0], t[1], t[2], t[3], (i + j + k) % 3);
        }
  derive_boundary(m);
  return m;
}

// ---- 2D -----------------------------------------------------------------------------------------

TEST(Conformity2D, triangulated_squares_conform) {
  for (int n : {1, 2, 5, 16}) expect_ok(is_conforming(square_grid(n)));
  Tri empty;
  expect_ok(is_conforming(empty));
}

TEST(Conformity2D, interior_constraints_are_allowed_unless_forbidden) {
  Tri m = square_grid(2);
  m.boundary.push_back({1, 4});  // the interior edge (0.5, 0) - (0.5, 0.5)
  m.boundary_marker.push_back(7);
  expect_ok(is_conforming(m));
  expect_fail(is_conforming(m, {.allow_interior_facets = false}),
              {"boundary facet 8 (1, 4)", "is interior", "triangles 0 and 3"});
}

TEST(Conformity2D, mismatched_array_sizes_fail) {
  Tri m = square_grid(1);
  m.cell_region.pop_back();
  expect_fail(is_conforming(m), {"cell_region has 1 entries for 2 cells"});
  m = square_grid(1);
  m.boundary_marker.push_back(0);
  expect_fail(is_conforming(m), {"boundary_marker has 5 entries for 4 boundary facets"});
}

TEST(Conformity2D, non_finite_and_missing_and_repeated_vertices_fail) {
  Tri m = square_grid(1);
  m.vertices[3][0] = std::nan("");
  expect_fail(is_conforming(m), {"vertex 3 (nan, 1) is not finite"});
  m = square_grid(1);
  m.cells[1][2] = 9;
  expect_fail(is_conforming(m), {"triangle 1 (0, 3, 9) refers to vertex 9", "4 vertices"});
  m = square_grid(1);
  m.cells[1] = {0, 3, 3};
  expect_fail(is_conforming(m), {"triangle 1 (0, 3, 3)", "uses vertex 3 twice"});
}

TEST(Conformity2D, a_flipped_triangle_fails) {
  Tri m = square_grid(2);
  std::swap(m.cells[5][1], m.cells[5][2]);
  expect_fail(is_conforming(m), {"triangle 5 (3, 6, 7)", "negatively oriented (clockwise)", "(0, 0.5)"});
}

TEST(Conformity2D, a_zero_area_triangle_fails) {
  Tri m;
  m.vertices = {{0, 0}, {0.1, 0.1}, {0.3, 0.3}};  // collinear, though 0.1 and 0.3 are inexact
  m.cells = {{0, 1, 2}};
  m.cell_region = {0};
  expect_fail(is_conforming(m), {"triangle 0 (0, 1, 2)", "degenerate", "collinear",
                                 "(0.10000000000000001, 0.10000000000000001)"});
}

TEST(Conformity2D, three_triangles_on_one_edge_fail) {
  Tri m;
  m.vertices = {{0, 0}, {1, 0}, {0.5, 1}, {0.5, -1}, {0.5, 2}};
  m.cells = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  m.cell_region = {0, 0, 0};
  // Triangles 0 and 2 both use 0 -> 1; and with triangle 1 the edge has three triangles.
  expect_fail(is_conforming(m), {"edge (0, 1)", "shared by 3 triangles 0, 1, 2", "at most 2"});
}

TEST(Conformity2D, overlapping_triangles_sharing_an_edge_in_the_same_direction_fail) {
  Tri m;
  m.vertices = {{0, 0}, {1, 0}, {0.5, 1}, {0.3, 0.5}};
  m.cells = {{0, 1, 2}, {0, 1, 3}};
  m.cell_region = {0, 0};
  expect_fail(is_conforming(m), {"triangles 0 and 1 share edge (0, 1)", "same orientation"});
}

TEST(Conformity2D, coincident_vertices_are_a_crack) {
  Tri m;
  m.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {1, 1}};
  m.cells = {{0, 1, 2}, {4, 5, 3}};
  m.cell_region = {0, 0};
  expect_fail(is_conforming(m), {"vertices 0 and 4 coincide at (0, 0)", "crack"});
}

TEST(Conformity2D, a_t_junction_fails) {
  // The hypotenuse of triangle 0 has the vertex (1, 1) of triangles 1 and 2 in its middle.
  Tri m;
  m.vertices = {{0, 0}, {2, 0}, {0, 2}, {2, 2}, {1, 1}};
  m.cells = {{0, 1, 2}, {1, 3, 4}, {4, 3, 2}};
  m.cell_region = {0, 0, 0};
  expect_fail(is_conforming(m), {"vertex 4 (1, 1) lies inside edge (1, 2) at (2, 0) - (0, 2)",
                                 "of triangle 0", "T-junction"});
}

TEST(Conformity2D, a_long_edge_with_many_hanging_vertices_fails) {
  // One big triangle below the diagonal x + y = 1, a fan of 16 thin ones above it whose
  // vertices on the diagonal (exact: k / 16) hang on the big triangle's hypotenuse.
  Tri m;
  const int n = 16;
  m.vertices = {{0, 0}, {1, 1}};
  for (int k = 0; k <= n; ++k) m.vertices.push_back({1 - double(k) / n, double(k) / n});
  m.cells.push_back({0, 2, std::uint32_t(2 + n)});
  for (int k = 0; k < n; ++k) m.cells.push_back({std::uint32_t(2 + k), 1, std::uint32_t(3 + k)});
  m.cell_region.assign(m.cells.size(), 0);
  expect_ok(is_conforming(Tri{m.vertices, {m.cells.begin() + 1, m.cells.end()},
                              std::vector<int>(n, 0), {}, {}},
                          {.allow_unreferenced_vertices = true}));
  expect_fail(is_conforming(m), {"lies inside edge (2, 18) at (1, 0) - (0, 1)", "T-junction"});
}

/// An n x n grid of squares of side h from (x0, y0), two triangles each, cells (i, j) for which
/// skip(i, j) is true left out; no boundary list. Appended to m (vertex ids offset).
template <class Skip>
void add_grid(Tri& m, int n, double x0, double y0, double h, Skip skip) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  auto id = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back({x0 + i * h, y0 + j * h});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (skip(i, j)) continue;
      m.cells.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.cells.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.cell_region.insert(m.cell_region.end(), {0, 0});
    }
}

TEST(Conformity2D, a_grid_with_holes_and_an_island_in_one_conforms) {
  // 6 x 6 squares without two 2 x 2 blocks (two holes inside the outline's box), and a separate
  // 1 x 1 grid inside the first hole (an island: a body inside a hole). Unused vertices allowed.
  Tri m;
  add_grid(m, 6, 0, 0, 1, [](int i, int j) {
    return (i >= 1 && i < 3 && j >= 1 && j < 3) || (i >= 3 && i < 5 && j >= 3 && j < 5);
  });
  add_grid(m, 2, 1.25, 1.25, 0.5, [](int, int) { return false; });
  expect_ok(is_conforming(m, {.allow_unreferenced_vertices = true}));
}

TEST(Conformity2D, a_grid_over_another_with_a_vertex_in_its_edge_fails) {
  // A 2 x 2 grid of half squares lying inside a 4 x 4 grid (covered twice, boundaries apart):
  // its vertex (2, 1.25) lies inside the big grid's edge (2, 1) - (2, 2).
  Tri m;
  add_grid(m, 4, 0, 0, 1, [](int, int) { return false; });
  add_grid(m, 2, 1.5, 1.25, 0.5, [](int, int) { return false; });
  expect_fail(is_conforming(m), {"lies inside edge", "T-junction"});
  // The same across the big grid's outline (the boundaries cross): (3, 2.25) in (3, 2) - (3, 3).
  Tri crossing;
  add_grid(crossing, 4, 0, 0, 1, [](int, int) { return false; });
  add_grid(crossing, 2, 3, 2.25, 1, [](int, int) { return false; });
  expect_fail(is_conforming(crossing), {"lies inside edge", "T-junction"});
}

TEST(Conformity2D, two_grids_apart_conform_and_a_vertex_hanging_in_one_is_found) {
  Tri m;
  add_grid(m, 3, 0, 0, 1, [](int, int) { return false; });
  add_grid(m, 3, 5, 0, 1, [](int, int) { return false; });
  expect_ok(is_conforming(m));
  // The second grid's square (0, 0) as three triangles, one with the midpoint of the square's
  // diagonal as a vertex: that point hangs inside the other triangle's diagonal.
  const std::size_t c = 18;  // the second grid's first triangle (5, 0) (6, 0) (6, 1)
  const auto v = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({5.5, 0.5});
  const auto t = m.cells[c];
  m.cells[c] = {t[0], t[1], v};
  m.cells.push_back({t[1], t[2], v});
  m.cell_region.push_back(0);
  expect_fail(is_conforming(m), {"(5.5, 0.5) lies inside edge", "T-junction"});
}

TEST(Conformity2D, unreferenced_vertices_fail_unless_allowed) {
  Tri m = square_grid(1);
  m.vertices.push_back({5, 5});
  m.vertices.push_back({6, 5});
  expect_fail(is_conforming(m), {"2 vertices are used by no triangle", "the first vertex 4 (5, 5)"});
  expect_ok(is_conforming(m, {.allow_unreferenced_vertices = true}));
}

TEST(Conformity2D, boundary_facets_must_be_edges_with_the_right_orientation) {
  Tri m = square_grid(1);
  m.boundary[0] = {0, 9};
  expect_fail(is_conforming(m), {"boundary facet 0 refers to vertex 9"});
  m = square_grid(1);
  m.boundary[0] = {1, 1};
  expect_fail(is_conforming(m), {"boundary facet 0 uses vertex 1 twice"});
  m = square_grid(2);
  m.boundary.push_back({0, 8});  // a diagonal across the whole square: no edge
  m.boundary_marker.push_back(1);
  expect_fail(is_conforming(m), {"boundary facet 8 (0, 8)", "is not an edge of any triangle"});
  m = square_grid(1);
  std::swap(m.boundary[1][0], m.boundary[1][1]);
  expect_fail(is_conforming(m), {"boundary facet 1 (3, 1)", "oriented against its triangle 0",
                                 "uses it as (1, 3)", "to its left"});
  m = square_grid(1);
  m.boundary.push_back({1, 0});
  m.boundary_marker.push_back(1);
  expect_fail(is_conforming(m), {"boundary facet 4 (1, 0)", "listed again", "boundary facet 0"});
}

TEST(Conformity2D, an_incomplete_boundary_list_fails_unless_empty_or_allowed) {
  Tri m = square_grid(3);
  m.boundary.erase(m.boundary.begin() + 5);
  m.boundary_marker.erase(m.boundary_marker.begin() + 5);
  expect_fail(is_conforming(m), {"boundary edge (7, 11)", "missing from the boundary list"});
  expect_ok(is_conforming(m, {.require_complete_boundary = false}));
  m.boundary.clear();
  m.boundary_marker.clear();
  expect_ok(is_conforming(m));
}

// ---- 3D -----------------------------------------------------------------------------------------

TEST(Conformity3D, kuhn_subdivided_cubes_conform) {
  for (int n : {1, 2, 4}) {
    const Tet m = kuhn_cubes(n);
    EXPECT_EQ(m.boundary.size(), std::size_t(12 * n * n));
    expect_ok(is_conforming(m));
  }
  expect_ok(is_conforming(Tet{}));
}

TEST(Conformity3D, interior_faces_may_be_listed_unless_forbidden) {
  Tet m = kuhn_cubes(1);
  // Tetrahedra 0 and 1 share the face of the diagonal with their common vertices.
  Tet::Facet shared{};
  {
    std::vector<std::uint32_t> a(m.cells[0].begin(), m.cells[0].end()), b(m.cells[1].begin(), m.cells[1].end()), both;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
    ASSERT_EQ(both.size(), 3u);
    std::copy(both.begin(), both.end(), shared.begin());
  }
  m.boundary.push_back(shared);
  m.boundary_marker.push_back(9);
  expect_ok(is_conforming(m));
  expect_fail(is_conforming(m, {.allow_interior_facets = false}),
              {"boundary facet 12", "is interior", "tetrahedra 0 and 1"});
}

TEST(Conformity3D, the_first_bad_tetrahedron_is_reported_whatever_the_thread_count) {
  // 18^3 cubes = 34992 tets: the orientation check runs in chunks of 16384 (in parallel); the
  // first bad tet in cell order is the one named, also when a later chunk finds its own first.
  Tet m = kuhn_cubes(18);
  ASSERT_GT(m.cells.size(), 2 * 16384u);
  std::swap(m.cells[30000][2], m.cells[30000][3]);
  std::swap(m.cells[20000][2], m.cells[20000][3]);
  for (int threads : {1, 2}) {
    treemesh::with_threads(threads, [&] {
      expect_fail(is_conforming(m), {"tetrahedron 20000", "negatively oriented"});
    });
  }
  std::swap(m.cells[20000][2], m.cells[20000][3]);
  std::swap(m.cells[5][2], m.cells[5][3]);
  for (int threads : {1, 2})
    treemesh::with_threads(threads, [&] { expect_fail(is_conforming(m), {"tetrahedron 5 ("}); });
}

TEST(Conformity3D, flipped_and_flat_tetrahedra_fail) {
  Tet m = kuhn_cubes(2);
  std::swap(m.cells[7][2], m.cells[7][3]);
  expect_fail(is_conforming(m), {"tetrahedron 7", "negatively oriented", "det[b - a, c - a, d - a] < 0"});
  Tet f;
  f.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25, 0.25, 0}};
  f.cells = {{0, 1, 2, 3}};
  f.cell_region = {0};
  expect_fail(is_conforming(f), {"tetrahedron 0 (0, 1, 2, 3)", "zero volume", "coplanar", "(0.25, 0.25, 0)"});
}

TEST(Conformity3D, a_face_of_three_tetrahedra_fails) {
  Tet m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.1, 0.1, 2}};
  add_tet(m, 0, 1, 2, 3);
  add_tet(m, 0, 1, 2, 4);
  add_tet(m, 0, 1, 2, 5);
  expect_fail(is_conforming(m), {"face (0, 1, 2)", "shared by 3 tetrahedra 0, 1, 2"});
}

TEST(Conformity3D, overlapping_tetrahedra_on_one_side_of_a_face_fail) {
  Tet m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 2}};
  add_tet(m, 0, 1, 2, 3);
  add_tet(m, 0, 1, 2, 4);
  expect_fail(is_conforming(m), {"tetrahedra 0 and 1 share face", "same orientation"});
}

TEST(Conformity3D, tetrahedra_meeting_along_an_edge_only_leave_a_non_manifold_boundary) {
  Tet m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, -0.5, 0}, {-0.5, -1, 0}};
  add_tet(m, 0, 1, 2, 3);
  add_tet(m, 0, 3, 4, 5);
  derive_boundary(m);
  expect_fail(is_conforming(m), {"not closed and manifold", "edge (0, 3)",
                                 "used by 4 boundary faces"});
}

TEST(Conformity3D, a_vertex_hanging_in_an_edge_fails) {
  Tet m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2},
                {1, 0, 0}, {0, -1, 0}, {2, -1, 0}, {1, -1, -1}};
  add_tet(m, 0, 1, 2, 3);
  add_tet(m, 4, 5, 6, 7);
  derive_boundary(m);
  expect_fail(is_conforming(m), {"vertex 4 (1, 0, 0) lies inside edge (0, 1) at (0, 0, 0) - (2, 0, 0)",
                                 "of tetrahedron 0", "hanging node"});
}

TEST(Conformity3D, a_vertex_hanging_in_a_face_fails) {
  Tet m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2},
                {0.5, 0.5, 0}, {0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
  add_tet(m, 0, 1, 2, 3);
  add_tet(m, 4, 5, 6, 7);
  derive_boundary(m);
  expect_fail(is_conforming(m), {"vertex 4 (0.5, 0.5, 0) lies inside face (0, 1, 2)",
                                 "of tetrahedron 0", "hanging node"});
  // Split the big tetrahedron's bottom face at that vertex: the tent over it is conforming.
  Tet t;
  t.vertices = m.vertices;
  add_tet(t, 0, 1, 4, 3);
  add_tet(t, 1, 2, 4, 3);
  add_tet(t, 2, 0, 4, 3);
  add_tet(t, 4, 5, 6, 7);
  derive_boundary(t);
  expect_ok(is_conforming(t));
}

TEST(Conformity3D, coincident_vertices_fail) {
  Tet m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  add_tet(m, 0, 1, 2, 3);
  add_tet(m, 4, 5, 6, 7);
  expect_fail(is_conforming(m), {"vertices 1 and 4 coincide at (1, 0, 0)"});
}

TEST(Conformity3D, an_open_or_misoriented_boundary_list_fails) {
  Tet m = kuhn_cubes(2);
  m.boundary.erase(m.boundary.begin() + 3);
  m.boundary_marker.erase(m.boundary_marker.begin() + 3);
  expect_fail(is_conforming(m), {"boundary face (", "of tetrahedron", "missing from the boundary list"});
  m = kuhn_cubes(1);
  std::swap(m.boundary[2][0], m.boundary[2][1]);
  expect_fail(is_conforming(m), {"boundary facet 2", "oriented against its tetrahedron", "outward"});
  m = kuhn_cubes(1);
  m.boundary.push_back({0, 1, 2});  // (0,0,0) (1,0,0) (0,1,0) is not a face of the Kuhn split
  m.boundary_marker.push_back(1);
  expect_fail(is_conforming(m), {"boundary facet 12 (0, 1, 2)", "is not a face of any tetrahedron"});
}

TEST(Conformity3D, unreferenced_vertices_fail_unless_allowed) {
  Tet m = kuhn_cubes(1);
  m.vertices.push_back({3, 3, 3});
  expect_fail(is_conforming(m), {"1 vertex is used by no tetrahedron", "vertex 8 (3, 3, 3)"});
  expect_ok(is_conforming(m, {.allow_unreferenced_vertices = true}));
}

}  // namespace
}  // namespace treemesh::mesh
