// The 2D mesher mesh2d/mesh2d.h, octilinear.h, quad_templates.h): the 16 templates, then
// property tests on hand-made and random PSLGs. After every run the independent validators
// (is_conforming, respects_input) must hold, the triangles must tile the domain (area), the
// template triangles must be exactly right isosceles, and the strip must meet its angle
// target away from small input angles. Exact mode: every angle exactly 45 or 90 degrees.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/input_angles.h"
#include "treemesh/pslg/input_domain.h"
#include "treemesh/mesh2d/mesh2d.h"
#include "treemesh/mesh2d/octilinear.h"
#include "treemesh/pslg/pslg_build.h"
#include "treemesh/pslg/pslg_check.h"
#include "treemesh/mesh2d/quad_templates.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/respects_input.h"

namespace treemesh::mesh {
namespace {

double signed_area(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

/// Exactly right isosceles: two legs of equal squared length meeting at a right angle (exact
/// for the dyadic coordinates of quadtree cells).
bool right_isosceles(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c) {
  const Vec<2> p[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const Vec<2>& o = p[i];
    const Vec<2>& u = p[(i + 1) % 3];
    const Vec<2>& v = p[(i + 2) % 3];
    const double ux = u[0] - o[0], uy = u[1] - o[1], vx = v[0] - o[0], vy = v[1] - o[1];
    if (ux * vx + uy * vy == 0 && ux * ux + uy * uy == vx * vx + vy * vy && ux * ux + uy * uy > 0)
      return true;
  }
  return false;
}

double mesh_area(const TriMesh& m) {
  double s = 0;
  for (const auto& c : m.cells) s += signed_area(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]]);
  return s;
}

/// Runs the mesher and every check that holds for any input; returns the mesh.
TriMesh mesh_and_check(const Pslg& p, const Mesh2dParams& params = {}, Mesh2dStats* st = nullptr) {
  check_pslg(p);
  Mesh2dStats local;
  Mesh2dStats& s = st ? *st : local;
  TriMesh m = mesh_pslg(p, params, &s);
  const auto conf = is_conforming(m);
  EXPECT_TRUE(conf.ok) << conf.message;
  const auto resp = respects_input(m, p);
  EXPECT_TRUE(resp.ok) << resp.message;
  const InputDomain domain(p, params.convex_hull);
  if (!params.convex_hull) {
    EXPECT_NEAR(mesh_area(m), domain.area(), 1e-9 * domain.area());
  }
  // Templates come first in the cell list.
  EXPECT_LE(s.template_triangles, m.cells.size());
  for (std::size_t c = 0; c < s.template_triangles; ++c) {
    const auto& t = m.cells[c];
    EXPECT_TRUE(right_isosceles(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]))
        << "template triangle " << c;
  }
  // Strip angles away from input angles below 60 degrees: the Delaunay refinement target.
  if (!s.exact) {
    const auto wedges = small_input_wedges(p, domain, 60.0);
    const auto near = near_small_wedges(m, p, wedges);
    const auto q = cell_qualities(m);
    for (std::size_t c = 0; c < q.size(); ++c) {
      EXPECT_EQ(q[c].orientation, 1) << "cell " << c;
      if (near[c]) continue;
      EXPECT_GE(q[c].min_angle, params.min_angle - 1e-6) << "cell " << c;
      EXPECT_LE(q[c].max_angle, 180 - 2 * params.min_angle + 1e-6) << "cell " << c;
    }
  }
  return m;
}

Pslg unit_square_with_square_hole(int outer_marker, int hole_marker) {
  Pslg p = pslg_from_polygons({{{0, 0}, {1, 0}, {1, 1}, {0, 1}},
                               {{0.3, 0.3}, {0.6, 0.3}, {0.6, 0.7}, {0.3, 0.7}}},
                              {{0.45, 0.5}});
  for (std::size_t s = 0; s < p.segments.size(); ++s)
    p.segment_markers[s] = s < 4 ? outer_marker : hole_marker;
  return p;
}

/// A random star-shaped polygon around (0.5, 0.5) with n vertices (radii in [0.2, 0.45]).
std::vector<Vec<2>> random_star(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> r(0.2, 0.45), jitter(-0.3, 0.3);
  std::vector<Vec<2>> ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + 0.5 + jitter(rng)) / n;
    const double rad = r(rng);
    ring.push_back({0.5 + rad * std::cos(a), 0.5 + rad * std::sin(a)});
  }
  return ring;
}

TEST(QuadTemplates, all_sixteen_masks_tile_the_cell_with_right_isosceles_triangles) {
  const Box<2> cell{{2.0, -1.0}, {2.5, -0.5}};  // side 0.5: dyadic, exact
  const double h = 0.5;
  for (int mask = 0; mask < 16; ++mask) {
    std::vector<Triangle2> tris;
    template_triangles(mask, cell, tris);
    EXPECT_EQ(tris.size(), mask == 0 ? 2u : 4u + std::popcount(unsigned(mask))) << mask;
    double area = 0;
    for (const auto& t : tris) {
      const double a = signed_area(t[0], t[1], t[2]);
      EXPECT_GT(a, 0) << "mask " << mask << ": clockwise triangle";
      area += a;
      EXPECT_TRUE(right_isosceles(t[0], t[1], t[2])) << "mask " << mask;
      const auto q = cell_quality<2>({t[0], t[1], t[2]});
      EXPECT_NEAR(q.min_angle, 45.0, 1e-12);
      EXPECT_NEAR(q.max_angle, 90.0, 1e-12);
    }
    EXPECT_EQ(area, h * h) << mask;
    // Side midpoints are triangle corners exactly when their bit is set.
    const Vec<2> mid[4] = {{2.25, -1.0}, {2.5, -0.75}, {2.25, -0.5}, {2.0, -0.75}};
    for (int i = 0; i < 4; ++i) {
      bool used = false;
      for (const auto& t : tris)
        for (const auto& v : t) used = used || (v[0] == mid[i][0] && v[1] == mid[i][1]);
      EXPECT_EQ(used, bool(mask & (1 << i))) << "mask " << mask << " side " << i;
    }
  }
}

TEST(Mesh2d, square_with_hole_keeps_markers_and_removes_the_hole) {
  const Pslg p = unit_square_with_square_hole(7, 9);
  Mesh2dParams params;
  params.max_size = 0.05;
  Mesh2dStats st;
  const TriMesh m = mesh_and_check(p, params, &st);
  EXPECT_GT(st.template_triangles, 0u);
  EXPECT_NEAR(mesh_area(m), 1.0 - 0.3 * 0.4, 1e-12);
  double len7 = 0, len9 = 0;
  for (std::size_t b = 0; b < m.boundary.size(); ++b) {
    const auto& x = m.vertices[m.boundary[b][0]];
    const auto& y = m.vertices[m.boundary[b][1]];
    const double len = std::hypot(y[0] - x[0], y[1] - x[1]);
    const bool outer = x[0] == 0 || x[0] == 1 || x[1] == 0 || x[1] == 1;
    EXPECT_EQ(m.boundary_marker[b], outer ? 7 : 9);
    (outer ? len7 : len9) += len;
  }
  EXPECT_NEAR(len7, 4.0, 1e-12);
  EXPECT_NEAR(len9, 1.4, 1e-12);
  // No triangle in the hole.
  for (const auto& c : m.cells) {
    const double gx = (m.vertices[c[0]][0] + m.vertices[c[1]][0] + m.vertices[c[2]][0]) / 3;
    const double gy = (m.vertices[c[0]][1] + m.vertices[c[1]][1] + m.vertices[c[2]][1]) / 3;
    EXPECT_FALSE(gx > 0.3 && gx < 0.6 && gy > 0.3 && gy < 0.7);
  }
}

TEST(Mesh2d, max_size_bounds_every_edge) {
  const Pslg p = pslg_from_polygons({{{0.1, 0.1}, {1.7, 0.2}, {1.3, 1.1}, {0.2, 0.9}}});
  for (double h : {0.5, 0.1, 0.03}) {
    Mesh2dParams params;
    params.max_size = h;
    const TriMesh m = mesh_and_check(p, params);
    for (const auto& c : m.cells)
      for (int i = 0; i < 3; ++i) {
        const auto& a = m.vertices[c[i]];
        const auto& b = m.vertices[c[(i + 1) % 3]];
        EXPECT_LE(std::hypot(b[0] - a[0], b[1] - a[1]), std::sqrt(2.0) * h * (1 + 1e-12));
      }
  }
}

TEST(Mesh2d, size_function_grades_the_mesh) {
  const Pslg p = pslg_from_polygons({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  Mesh2dParams params;
  params.size_function = [](const Vec<2>& x) { return 0.01 + 0.3 * std::hypot(x[0], x[1]); };
  Mesh2dStats st;
  const TriMesh m = mesh_and_check(p, params, &st);
  std::size_t near_origin = 0, far = 0;
  for (const auto& c : m.cells) {
    const auto& a = m.vertices[c[0]];
    (std::hypot(a[0], a[1]) < 0.2 ? near_origin : far)++;
  }
  EXPECT_GT(near_origin, far / 4) << "grading: most triangles near the fine corner";
  EXPECT_GT(st.template_triangles, m.cells.size() / 4);
}

TEST(Mesh2d, regions_get_their_attribute_and_area_bound) {
  Pslg p = pslg_from_polygons({{{0, 0}, {2, 0}, {2, 1}, {0, 1}}});
  // A vertical segment splits the rectangle into two regions.
  p.vertices.push_back({1, 0});
  p.vertices.push_back({1, 1});
  // Replace the bottom and top edges by halves so that (1,0) and (1,1) are on them.
  p.segments = {{0, 4}, {4, 1}, {1, 2}, {2, 5}, {5, 3}, {3, 0}, {4, 5}};
  p.segment_markers.assign(p.segments.size(), 1);
  p.regions.push_back({{0.5, 0.5}, 3.0, -1});
  p.regions.push_back({{1.5, 0.5}, 5.0, 0.002});
  for (bool exact : {true, false}) {  // integer input: de Berg's exact mode, and the strip
    SCOPED_TRACE(exact ? "exact" : "strip");
    Mesh2dParams params;
    params.exact = exact;
    const TriMesh m = mesh_and_check(p, params);
    std::size_t right = 0;
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      const auto& t = m.cells[c];
      const double gx = (m.vertices[t[0]][0] + m.vertices[t[1]][0] + m.vertices[t[2]][0]) / 3;
      EXPECT_EQ(m.cell_region[c], gx < 1 ? 3 : 5);
      if (gx > 1) {
        ++right;
        EXPECT_LE(signed_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]), 0.002 * (1 + 1e-12));
      }
    }
    EXPECT_GE(right, 500u);  // area 1 / 0.002
  }
}

TEST(Mesh2d, dangling_segments_and_free_points_are_respected) {
  Pslg p = pslg_from_polygons({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  const std::uint32_t b = static_cast<std::uint32_t>(p.vertices.size());
  p.vertices.insert(p.vertices.end(), {{0.2, 0.2}, {0.45, 0.37}, {0.7, 0.81}, {0.33, 0.77}, {0.8, 0.2}});
  p.segments.push_back({b, b + 1});      // a free-standing segment
  p.segments.push_back({1, b + 4});      // dangling from the outline's corner (1, 0)
  p.segment_markers.resize(p.segments.size(), 4);
  Mesh2dParams params;
  params.max_size = 0.1;
  const TriMesh m = mesh_and_check(p, params);
  // Interior segments appear in the boundary list once, with their marker.
  std::size_t interior = 0;
  for (std::size_t k = 0; k < m.boundary.size(); ++k) interior += m.boundary_marker[k] == 4;
  EXPECT_GE(interior, 2u);
}

TEST(Mesh2d, random_star_polygons_with_points) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(0.35, 0.65);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Vec<2>> ring = random_star(rng, 6 + trial * 3);
    Pslg p = pslg_from_polygons({ring});
    for (int k = 0; k < trial; ++k) p.vertices.push_back({u(rng), u(rng)});
    try {
      check_pslg(p);
    } catch (const InputError&) {
      continue;  // a free point on a segment: not this test's business
    }
    Mesh2dParams params;
    params.max_size = trial % 2 ? 0.05 : 0;
    SCOPED_TRACE("trial " + std::to_string(trial));
    mesh_and_check(p, params);
  }
}

TEST(Mesh2d, random_polygons_with_random_holes) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> inner(0.05, 0.15);
  for (int trial = 0; trial < 8; ++trial) {
    // Outer star radii >= 0.2 around (0.5, 0.5); the hole is a star of radii < 0.15 around it.
    const std::vector<Vec<2>> outer = random_star(rng, 8 + 2 * trial);
    std::vector<Vec<2>> hole;
    const int n = 5 + trial;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n, r = inner(rng);
      hole.push_back({0.5 + r * std::cos(a), 0.5 + r * std::sin(a)});
    }
    const Pslg p = pslg_from_polygons({outer, hole}, {{0.5, 0.5}});
    Mesh2dParams params;
    params.max_size = trial % 2 ? 0.04 : 0;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const TriMesh m = mesh_and_check(p, params);
    for (const auto& c : m.cells) {  // nothing inside the hole's inscribed disk
      const double gx = (m.vertices[c[0]][0] + m.vertices[c[1]][0] + m.vertices[c[2]][0]) / 3;
      const double gy = (m.vertices[c[0]][1] + m.vertices[c[1]][1] + m.vertices[c[2]][1]) / 3;
      EXPECT_GT(std::hypot(gx - 0.5, gy - 0.5), 0.05 * std::cos(M_PI / n) - 1e-12);
    }
  }
}

TEST(Mesh2d, point_sets_mesh_their_enlarged_bounding_box) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec<2>> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({g(rng) * (i % 3 ? 0.01 : 1.0), g(rng)});
  const Pslg p = pslg_for_points(pts, 0.1);
  ASSERT_EQ(p.vertices.size(), pts.size() + 4);
  Mesh2dStats st;
  const TriMesh m = mesh_and_check(p, {}, &st);
  EXPECT_GT(st.template_triangles, 0u);
  EXPECT_GE(m.vertices.size(), pts.size() + 4);
}

TEST(Mesh2d, convex_hull_mode_meshes_the_hull_of_an_open_polyline) {
  Pslg p = pslg_from_points({{0.1, 0.2}, {1.3, 0.1}, {1.0, 1.2}, {0.4, 0.9}, {0.7, 0.5}});
  p.segments = {{0, 4}, {4, 2}};
  p.segment_markers = {2, 2};
  EXPECT_THROW(mesh_pslg(p), InputError);  // nothing enclosed without -c
  Mesh2dParams params;
  params.convex_hull = true;
  const TriMesh m = mesh_and_check(p, params);
  const double hull = signed_area({0.1, 0.2}, {1.3, 0.1}, {1.0, 1.2}) +
                      signed_area({0.1, 0.2}, {1.0, 1.2}, {0.4, 0.9});
  EXPECT_NEAR(mesh_area(m), hull, 1e-12);
}

TEST(Mesh2d, exact_mode_gives_only_45_and_90_degree_angles) {
  // Octilinear integer input: an L-shape with a 45-degree cut, a diamond hole, a diagonal
  // dangling segment and a free point.
  Pslg p = pslg_from_polygons({{{0, 0}, {24, 0}, {24, 8}, {12, 20}, {0, 20}},
                               {{6, 4}, {9, 7}, {6, 10}, {3, 7}}},
                              {{6, 7}});
  const std::uint32_t b = static_cast<std::uint32_t>(p.vertices.size());
  p.vertices.push_back({14, 2});
  p.vertices.push_back({19, 7});
  p.vertices.push_back({4, 15});
  p.segments.push_back({b, b + 1});
  p.segment_markers.push_back(5);
  ASSERT_TRUE(is_octilinear_integer(p));
  for (double h : {0.0, 3.0, 0.5}) {
    Mesh2dParams params;
    params.max_size = h;
    Mesh2dStats st;
    const TriMesh m = mesh_and_check(p, params, &st);
    EXPECT_TRUE(st.exact);
    EXPECT_EQ(st.template_triangles, m.cells.size());
    for (const auto& c : m.cells) {
      ASSERT_TRUE(right_isosceles(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]]));
      const auto q = cell_quality<2>({m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]]});
      EXPECT_NEAR(q.min_angle, 45, 1e-12);
      EXPECT_NEAR(q.max_angle, 90, 1e-12);
    }
    EXPECT_EQ(mesh_area(m), 24.0 * 20 - 0.5 * 12 * 12 - 18.0);
  }
  // The same input without exact mode goes through the strip and is still valid.
  Mesh2dParams off;
  off.exact = false;
  Mesh2dStats st;
  mesh_and_check(p, off, &st);
  EXPECT_FALSE(st.exact);
}

TEST(Mesh2d, exact_mode_on_random_integer_points) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> c(1, 63);
  for (int trial = 0; trial < 5; ++trial) {
    Pslg p = pslg_from_polygons({{{0, 0}, {64, 0}, {64, 64}, {0, 64}}});
    for (int k = 0; k < 40; ++k) {
      const Vec<2> x{double(c(rng)), double(c(rng))};
      bool dup = false;
      for (const auto& v : p.vertices) dup = dup || (v[0] == x[0] && v[1] == x[1]);
      if (!dup) p.vertices.push_back(x);
    }
    Mesh2dStats st;
    const TriMesh m = mesh_and_check(p, {}, &st);
    EXPECT_TRUE(st.exact);
    const auto q = quality_report(m);
    EXPECT_NEAR(q.min_angle, 45, 1e-12);
    EXPECT_NEAR(q.max_angle, 90, 1e-12);
  }
}

TEST(Mesh2d, bad_parameters_and_inputs_are_refused) {
  const Pslg p = unit_square_with_square_hole(1, 2);
  Mesh2dParams params;
  params.min_angle = 40;
  EXPECT_THROW(mesh_pslg(p, params), ParameterError);
  EXPECT_THROW(mesh_pslg(Pslg{}), InputError);
  try {
    Pslg open = pslg_from_points({{0, 0}, {1, 0}, {1, 1}});
    open.segments = {{0, 1}, {1, 2}};
    open.segment_markers = {0, 0};
    mesh_pslg(open);
    ADD_FAILURE() << "an open polyline meshed without --convex-hull";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("enclose no region"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace treemesh::mesh
