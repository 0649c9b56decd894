// Feature detection (surface/surface_features.h) on analytic solids built here: boxes (rotated,
// inward, with a cavity), a wedge with a 30-degree crease, an L-bracket (a concave crease), a
// faceted cylinder (closed rim loops), group borders on a flat face, user edges; and a sphere
// without features.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "support/solids.h"
#include "treemesh/core/error.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {
namespace {

using Tri = std::array<std::uint32_t, 3>;

/// The prism over the counter-clockwise polygon `poly` from z = 0 to z = h: caps from
/// `cap` (triangles of polygon indices, counter-clockwise), sides split into two triangles.
TriangleSurface extrude(const std::vector<std::array<double, 2>>& poly, const std::vector<Tri>& cap,
                        double h) {
  TriangleSurface s;
  const auto n = static_cast<std::uint32_t>(poly.size());
  for (double z : {0.0, h})
    for (const auto& p : poly) s.vertices.push_back({p[0], p[1], z});
  for (const auto& t : cap) {
    s.triangles.push_back({t[0], t[2], t[1]});              // bottom, facing -z
    s.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});  // top
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    s.triangles.push_back({i, j, j + n});
    s.triangles.push_back({i, j + n, i + n});
  }
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

std::vector<Tri> fan(std::size_t n) {
  std::vector<Tri> t;
  for (std::uint32_t k = 1; k + 1 < n; ++k) t.push_back({0, k, k + 1});
  return t;
}

TriangleSurface box(double x, double y, double z) {
  return extrude({{0, 0}, {x, 0}, {x, y}, {0, y}}, fan(4), z);
}

TriangleSurface cylinder(int n) { return testing::faceted_cylinder(n); }

/// An icosahedron subdivided twice, on the unit sphere.
TriangleSurface sphere() {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleSurface s;
  s.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < 2; ++level) {
    std::vector<Tri> next;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto m = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, fresh] = mid.try_emplace(key, static_cast<std::uint32_t>(s.vertices.size()));
      if (fresh) {
        Vec<3> p;
        for (int k = 0; k < 3; ++k) p[k] = (s.vertices[a][k] + s.vertices[b][k]) / 2;
        s.vertices.push_back(p);
      }
      return it->second;
    };
    for (const auto& f : s.triangles) {
      const auto ab = m(f[0], f[1]), bc = m(f[1], f[2]), ca = m(f[2], f[0]);
      next.insert(next.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    s.triangles = next;
  }
  for (auto& p : s.vertices) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (auto& x : p) x /= r;
  }
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

SurfaceFeatures features(const TriangleSurface& s, const FeatureParams& p = {}) {
  check_closed_surface(s);
  const SurfaceIndex index(s);
  return detect_features(s, index, p);
}

/// Every curve is a chain of its edges; open curves run corner to corner, loops have none.
void expect_consistent(const SurfaceFeatures& f) {
  std::vector<int> uses(f.edges.size(), 0);
  for (const auto& c : f.curves) {
    ASSERT_EQ(c.vertices.size(), c.edges.size() + 1);
    for (std::size_t k = 0; k < c.edges.size(); ++k) {
      const FeatureEdge& e = f.edges[c.edges[k]];
      ++uses[c.edges[k]];
      EXPECT_EQ(std::minmax(c.vertices[k], c.vertices[k + 1]), std::minmax(e.a, e.b));
    }
    const bool front = std::binary_search(f.corners.begin(), f.corners.end(), c.vertices.front());
    const bool back = std::binary_search(f.corners.begin(), f.corners.end(), c.vertices.back());
    EXPECT_EQ(c.closed, !front);
    EXPECT_EQ(front, back);
    for (std::size_t k = 1; k + 1 < c.vertices.size(); ++k)
      EXPECT_FALSE(std::binary_search(f.corners.begin(), f.corners.end(), c.vertices[k]));
  }
  EXPECT_EQ(uses, std::vector<int>(f.edges.size(), 1));  // each edge in exactly one curve
}

TEST(SurfaceFeatures, a_box_has_twelve_creases_and_eight_corners) {
  const SurfaceFeatures f = features(box(2, 1, 1));
  EXPECT_EQ(f.edges.size(), 12u);
  EXPECT_EQ(f.corners.size(), 8u);
  EXPECT_EQ(f.curves.size(), 12u);
  EXPECT_EQ(f.crease_edges, 12u);
  EXPECT_EQ(f.group_border_edges, 0u);
  for (const auto& e : f.edges) EXPECT_NEAR(e.dihedral, 90, 1e-9);
  EXPECT_NEAR(f.sharpest_convex, 90, 1e-9);
  expect_consistent(f);
}

TEST(SurfaceFeatures, rotations_translations_and_inward_orientation_change_nothing) {
  const TriangleSurface b = box(2, 1, 1);
  const SurfaceFeatures ref = features(b);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 10; ++trial) {
    // A random rotation (normalised quaternion), a random offset, and every other trial inward.
    double q[4] = {u(rng), u(rng), u(rng), u(rng)};
    const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& x : q) x /= l;
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    TriangleSurface s = b;
    const Vec<3> t{1e3 * u(rng), 1e3 * u(rng), 1e3 * u(rng)};
    for (auto& p : s.vertices) {
      const Vec<3> o = p;
      for (int i = 0; i < 3; ++i) p[i] = r[i][0] * o[0] + r[i][1] * o[1] + r[i][2] * o[2] + t[i];
    }
    if (trial % 2)
      for (auto& tri : s.triangles) std::swap(tri[1], tri[2]);
    const SurfaceFeatures f = features(s);
    ASSERT_EQ(f.edges.size(), ref.edges.size()) << trial;
    for (std::size_t i = 0; i < f.edges.size(); ++i) {
      EXPECT_EQ(std::pair(f.edges[i].a, f.edges[i].b), std::pair(ref.edges[i].a, ref.edges[i].b));
      EXPECT_NEAR(f.edges[i].dihedral, ref.edges[i].dihedral, 1e-9);
    }
    EXPECT_EQ(f.corners, ref.corners);
    EXPECT_EQ(f.curves.size(), ref.curves.size());
  }
}

TEST(SurfaceFeatures, a_wedge_with_a_30_degree_crease) {
  const double a = 30 * std::numbers::pi / 180;
  const SurfaceFeatures f =
      features(extrude({{0, 0}, {1, 0}, {std::cos(a), std::sin(a)}}, fan(3), 1));
  EXPECT_EQ(f.edges.size(), 9u);
  EXPECT_EQ(f.corners.size(), 6u);
  EXPECT_NEAR(f.sharpest_convex, 30, 1e-9);
  // The crease at the apex (vertices 0 and 3) is the 30-degree one.
  const auto it = std::find_if(f.edges.begin(), f.edges.end(),
                               [](const FeatureEdge& e) { return e.a == 0 && e.b == 3; });
  ASSERT_NE(it, f.edges.end());
  EXPECT_NEAR(it->dihedral, 30, 1e-9);
  expect_consistent(f);
}

TEST(SurfaceFeatures, an_l_bracket_has_one_concave_crease) {
  const SurfaceFeatures f = features(extrude({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}},
                                             {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {3, 4, 5}}, 1));
  EXPECT_EQ(f.edges.size(), 18u);
  EXPECT_EQ(f.corners.size(), 12u);
  EXPECT_NEAR(f.sharpest_concave, 270, 1e-9);
  EXPECT_NEAR(f.sharpest_convex, 90, 1e-9);
  int concave = 0;
  for (const auto& e : f.edges) concave += e.dihedral > 180;
  EXPECT_EQ(concave, 1);
  expect_consistent(f);
}

TEST(SurfaceFeatures, a_box_with_a_cavity_has_concave_inner_creases) {
  TriangleSurface s = box(3, 3, 3);
  TriangleSurface inner = box(1, 1, 1);
  const auto off = static_cast<std::uint32_t>(s.vertices.size());
  for (auto p : inner.vertices) s.vertices.push_back({p[0] + 1, p[1] + 1, p[2] + 1});
  for (auto t : inner.triangles) s.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  s.triangle_tag.assign(s.triangles.size(), 0);
  const SurfaceFeatures f = features(s);
  ASSERT_EQ(f.edges.size(), 24u);
  for (const auto& e : f.edges) EXPECT_NEAR(e.dihedral, e.a >= off ? 270 : 90, 1e-9) << e.a;
}

TEST(SurfaceFeatures, a_cylinder_has_two_rim_loops_and_no_corner) {
  const SurfaceFeatures f = features(cylinder(32));  // sides turn 11.25 degrees: no crease
  EXPECT_EQ(f.edges.size(), 64u);
  EXPECT_TRUE(f.corners.empty());
  ASSERT_EQ(f.curves.size(), 2u);
  for (const auto& c : f.curves) {
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.edges.size(), 32u);
    EXPECT_EQ(c.vertices.front(), c.vertices.back());
  }
  expect_consistent(f);
  // A coarse cylinder (6 sides turn 60 degrees) has its side edges too: 6 + 12 edges, 12 corners.
  const SurfaceFeatures h = features(cylinder(6));
  EXPECT_EQ(h.edges.size(), 18u);
  EXPECT_EQ(h.corners.size(), 12u);
  // With a 70-degree threshold only the rims (90) remain, and the rim's 60-degree turns are
  // below it too: two loops again.
  const SurfaceFeatures k = features(cylinder(6), {.feature_angle = 70});
  EXPECT_EQ(k.edges.size(), 12u);
  EXPECT_TRUE(k.corners.empty());
}

TEST(SurfaceFeatures, a_sphere_has_none_and_angle_zero_turns_detection_off) {
  const SurfaceFeatures f = features(sphere());
  EXPECT_TRUE(f.edges.empty());
  EXPECT_TRUE(f.curves.empty());
  EXPECT_TRUE(features(box(1, 1, 1), {.feature_angle = 0}).edges.empty());
}

TEST(SurfaceFeatures, group_borders_and_user_edges_are_features_even_when_flat) {
  TriangleSurface b = box(1, 1, 1);
  // extrude's order: triangles 0 and 2 are the bottom cap, 1 and 3 the top (4, 5, 6) and
  // (4, 6, 7). Triangle 3 in its own group: its three edges are group borders.
  b.triangle_tag[3] = 1;
  const SurfaceFeatures f = features(b, {.feature_angle = 0});
  ASSERT_EQ(f.edges.size(), 3u);
  for (const auto& e : f.edges) EXPECT_TRUE(e.group_border);
  EXPECT_NEAR(f.edges[0].dihedral, 180, 1e-9);  // (4, 6): the flat diagonal
  EXPECT_NEAR(f.edges[1].dihedral, 90, 1e-9);   // (4, 7)
  EXPECT_TRUE(f.corners.empty());               // one loop; kinks are not looked for at angle 0
  ASSERT_EQ(f.curves.size(), 1u);
  EXPECT_TRUE(f.curves[0].closed);
  const SurfaceFeatures g = features(b);
  EXPECT_EQ(g.edges.size(), 13u);
  EXPECT_EQ(g.group_border_edges, 3u);
  EXPECT_EQ(g.crease_edges, 12u);
  EXPECT_EQ(g.corners.size(), 8u);
  EXPECT_EQ(g.curves.size(), 13u);
  expect_consistent(g);
  // A bottom diagonal by hand: (0, 2) is an edge of the bottom cap's fan.
  const SurfaceFeatures u = features(box(1, 1, 1), {.feature_angle = 30, .user_edges = {{2, 0}}});
  EXPECT_EQ(u.edges.size(), 13u);
  EXPECT_EQ(u.user_edges, 1u);
  EXPECT_THROW(features(box(1, 1, 1), {.feature_angle = 30, .user_edges = {{0, 7}}}),
               ParameterError);
  EXPECT_THROW(features(box(1, 1, 1), {.feature_angle = 180}), ParameterError);
}

}  // namespace
}  // namespace treemesh::mesh
