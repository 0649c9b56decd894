// SurfaceIndex: its own linear test of an oriented manifold soup decides as CGAL's
// is_polygon_soup_a_polygon_mesh does (random defects on closed solids), and
// nearest_triangle with a start hint finds a nearest triangle whatever the hint (its distance
// equals the brute-force minimum over all triangles).
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "support/boxes.h"
#include "support/solids.h"
#include "treemesh/core/error.h"
#include "treemesh/surface/surface_index.h"

namespace {

using namespace treemesh;
using namespace treemesh::mesh;

/// Squared distance from p to triangle abc in closed form (an oracle independent of CGAL):
/// the minimum over the interior projection (when inside) and the three edges.
double segment_d2(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b) {
  Vec<3> ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ap{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = l2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (ap[k] - t * ab[k]) * (ap[k] - t * ab[k]);
  return d2;
}

double triangle_d2(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
  const Vec<3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Vec<3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  const Vec<3> w{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double h = (w[0] * n[0] + w[1] * n[1] + w[2] * n[2]) / nn;
  const Vec<3> q{p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]};
  // q inside abc: the three sub-triangles have the orientation of n.
  auto side = [&](const Vec<3>& x, const Vec<3>& y) {
    const Vec<3> e{y[0] - x[0], y[1] - x[1], y[2] - x[2]}, f{q[0] - x[0], q[1] - x[1], q[2] - x[2]};
    const Vec<3> c2{e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2],
                    e[0] * f[1] - e[1] * f[0]};
    return c2[0] * n[0] + c2[1] * n[1] + c2[2] * n[2];
  };
  if (side(a, b) >= 0 && side(b, c) >= 0 && side(c, a) >= 0) return h * h * nn;
  return std::min({segment_d2(p, a, b), segment_d2(p, b, c), segment_d2(p, c, a)});
}

bool cgal_says_polygon_mesh(const TriangleSurface& s) {
  std::vector<std::vector<std::size_t>> polys;
  for (const auto& t : s.triangles) polys.push_back({t[0], t[1], t[2]});
  return CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polys);
}

bool index_accepts(const TriangleSurface& s) {
  try {
    const SurfaceIndex index(s);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

TEST(SurfaceIndex, accepts_exactly_the_soups_cgal_calls_polygon_meshes) {
  std::mt19937 rng(3);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Two boxes (apart, or sharing a corner point: two fans at one vertex), or a cylinder.
    TriangleSurface s = trial % 3 == 0 ? treemesh::testing::faceted_cylinder(5 + trial % 7)
                                       : treemesh::testing::box_surface({0, 0, 0}, {1, 1, 1});
    if (trial % 3 != 0) {
      const TriangleSurface b = treemesh::testing::box_surface({1, 1, 1}, {2, 2, 2});
      const auto off = static_cast<std::uint32_t>(s.vertices.size());
      s.vertices.insert(s.vertices.end(), b.vertices.begin(), b.vertices.end());
      for (auto t : b.triangles) s.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
      if (trial % 3 == 2) {
        // Weld the second box's corner (1, 1, 1) onto the first's: a pinched vertex.
        std::uint32_t from = 0, to = 0;
        for (std::uint32_t v = 0; v < off; ++v)
          if (s.vertices[v] == Vec<3>{1, 1, 1}) to = v;
        for (std::uint32_t v = off; v < s.vertices.size(); ++v)
          if (s.vertices[v] == Vec<3>{1, 1, 1}) from = v;
        for (auto& t : s.triangles)
          for (auto& v : t)
            if (v == from) v = to;
      }
    }
    std::uniform_int_distribution<std::size_t> tri(0, s.triangles.size() - 1);
    switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
      case 0:
        break;  // as built
      case 1:
        std::swap(s.triangles[tri(rng)][1], s.triangles[tri(rng)][2]);
        break;  // flipped
      case 2:
        s.triangles.push_back(s.triangles[tri(rng)]);
        break;  // doubled
      case 3:
        s.triangles.erase(s.triangles.begin() + tri(rng));
        break;   // a hole
      case 4: {  // a repeated vertex in one triangle
        auto& t = s.triangles[tri(rng)];
        t[2] = t[0];
        break;
      }
    }
    const bool want = cgal_says_polygon_mesh(s);
    EXPECT_EQ(index_accepts(s), want) << "trial " << trial;
    (want ? accepted : refused) += 1;
  }
  EXPECT_GT(accepted, 50);
  EXPECT_GT(refused, 50);
}

TEST(SurfaceIndex, nearest_triangle_from_any_hint_is_a_nearest_triangle) {
  const TriangleSurface s = treemesh::testing::faceted_cylinder(48);
  const SurfaceIndex index(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::uniform_int_distribution<std::size_t> pick(0, s.triangles.size() - 1);
  auto d2 = [&](const Vec<3>& p, std::size_t t) {
    const auto& tri = s.triangles[t];
    return triangle_d2(p, s.vertices[tri[0]], s.vertices[tri[1]], s.vertices[tri[2]]);
  };
  for (int i = 0; i < 400; ++i) {
    const Vec<3> p{u(rng), u(rng), u(rng)};
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < s.triangles.size(); ++t) best = std::min(best, d2(p, t));
    const double tol = 1e-12 * (1 + best);
    EXPECT_NEAR(d2(p, index.nearest_triangle(p)), best, tol) << i;
    for (int h = 0; h < 3; ++h)
      EXPECT_NEAR(d2(p, index.nearest_triangle(p, pick(rng))), best, tol) << i;
    // The hint is the answer itself, or a triangle on the far side.
    const std::size_t self = index.nearest_triangle(p);
    EXPECT_EQ(index.nearest_triangle(p, self), self);
  }
}

}  // namespace
