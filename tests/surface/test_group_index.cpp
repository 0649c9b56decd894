// Closest points per boundary group (surface/group_index.h) against a brute-force oracle: every
// triangle of the group tried with closest_on_triangle.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "support/solids.h"
#include "treemesh/core/parallel.h"
#include "treemesh/surface/group_index.h"

namespace treemesh::mesh {
namespace {

double dist2(const Vec<3>& a, const Vec<3>& b) {
  return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
         (a[2] - b[2]) * (a[2] - b[2]);
}

/// The faceted cylinder with its triangles in three groups by the side of their centroid.
TriangleSurface grouped_cylinder() {
  TriangleSurface s = testing::faceted_cylinder(24);
  s.triangle_tag.resize(s.triangles.size());
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    double x = 0, z = 0;
    for (auto v : s.triangles[t]) x += s.vertices[v][0] / 3, z += s.vertices[v][2] / 3;
    s.triangle_tag[t] = x < -0.2 ? 3 : (z < 0.5 ? 7 : 11);
  }
  return s;
}

/// The oracle: the squared distance from p to the nearest triangle of `tag`.
double brute(const TriangleSurface& s, int tag, const Vec<3>& p) {
  double best = 1e300;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangle_tag[t] != tag) continue;
    const auto& c = s.triangles[t];
    best = std::min(best, dist2(p, closest_on_triangle(p, s.vertices[c[0]], s.vertices[c[1]],
                                                       s.vertices[c[2]])));
  }
  return best;
}

TEST(GroupIndex, closest_closest_near_and_within_agree_with_brute_force) {
  const TriangleSurface s = grouped_cylinder();
  const GroupIndex g(s);
  EXPECT_TRUE(g.has(3) && g.has(7) && g.has(11));
  EXPECT_FALSE(g.has(5));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::uniform_int_distribution<std::size_t> any(0, s.triangles.size() - 1);
  int inside = 0, outside = 0;
  for (int k = 0; k < 600; ++k) {
    const int tag = k % 3 == 0 ? 3 : (k % 3 == 1 ? 7 : 11);
    const Vec<3> p{u(rng), u(rng), u(rng) + 0.5};
    const double want = brute(s, tag, p);
    double d2 = 0;
    std::size_t tri = 0;
    g.closest(tag, p, &d2, &tri);
    EXPECT_NEAR(d2, want, 1e-12) << k;
    EXPECT_EQ(s.triangle_tag[tri], tag);
    // Any hint (of the group or not) gives the same distance.
    double d2h = 0;
    g.closest_near(tag, p, any(rng), &d2h, nullptr);
    EXPECT_NEAR(d2h, want, 1e-12) << k;
    g.closest_near(tag, p, tri, &d2h, nullptr);
    EXPECT_NEAR(d2h, want, 1e-12) << k;
    // within() at tolerances just above and below the true distance.
    const double d = std::sqrt(want);
    EXPECT_TRUE(g.within(tag, p, d * (1 + 1e-9) + 1e-12)) << k;
    if (d > 1e-6) EXPECT_FALSE(g.within(tag, p, d * (1 - 1e-6))) << k;
    (d < 0.3 ? inside : outside)++;
  }
  EXPECT_GT(inside, 20);  // the tolerance cases near the surface are exercised
  EXPECT_GT(outside, 20);
  // A group that does not exist: nothing is near.
  double d2 = 0;
  const Vec<3> p{0.1, 0.2, 0.3};
  EXPECT_EQ(g.closest(5, p, &d2), p);
  EXPECT_EQ(d2, 1e300);
  EXPECT_FALSE(g.within(5, p, 1e9));
}

TEST(GroupIndex, after_build_trees_queries_from_several_threads_give_the_serial_points) {
  const TriangleSurface s = grouped_cylinder();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Vec<3>> p(4000);
  for (auto& x : p) x = {u(rng), u(rng), u(rng) + 0.5};
  const auto tag = [](std::size_t k) { return k % 3 == 0 ? 3 : (k % 3 == 1 ? 7 : 11); };
  const GroupIndex serial(s);
  std::vector<Vec<3>> want(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) want[k] = serial.closest(tag(k), p[k]);
  const GroupIndex g(s);
  g.build_trees();
  std::vector<Vec<3>> got(p.size());
  parallel::with_threads(2, [&] {
    parallel::for_chunks(p.size(), 64, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) got[k] = g.closest(tag(k), p[k]);
    });
  });
  EXPECT_EQ(got, want);
}

}  // namespace
}  // namespace treemesh::mesh
