// Sampled two-sided Hausdorff distance between a mesh boundary and a surface
// (surface_distance.h).
#include "treemesh/check/surface_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/parallel.h"

namespace treemesh::mesh {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 pt(const Vec<3>& v) { return {v[0], v[1], v[2]}; }

struct OneSided {
  double max = 0, sum = 0;
  std::size_t count = 0;
};

/// The samples of triangle t after its corners: its centroid, or with refine > 0 a barycentric
/// grid of refine + 2 points per edge.
template <class F>
void triangle_samples(const Triangle& t, int refine, F&& sample) {
  if (refine <= 0) {
    sample(CGAL::centroid(t[0], t[1], t[2]));
    return;
  }
  const int n = refine + 1;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      if (i == n || j == n || i + j == 0) continue;  // the corners: sampled as vertices
      const double a = double(i) / n, b = double(j) / n, c = 1 - a - b;
      sample(K::Point_3(a * t[0].x() + b * t[1].x() + c * t[2].x(),
                        a * t[0].y() + b * t[1].y() + c * t[2].y(),
                        a * t[0].z() + b * t[1].z() + c * t[2].z()));
    }
}

/// Distances from the samples of `from` (vertices `pts`, once each, then the samples of each
/// triangle) to `to`. The distances are found in parallel, each into its own slot; the maximum
/// and the sum are then taken in sample order (the serial sum, for every thread count).
OneSided one_sided(const std::vector<K::Point_3>& pts, const std::vector<Triangle>& from,
                   const std::vector<Triangle>& to, int refine) {
  Tree tree(to.begin(), to.end());
  tree.accelerate_distance_queries();
  std::size_t per = 0;  // samples per triangle
  triangle_samples(from.front(), refine, [&](const K::Point_3&) { ++per; });
  std::vector<double> d(pts.size() + per * from.size());
  parallel::for_chunks(pts.size(), 1024, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) d[k] = std::sqrt(tree.squared_distance(pts[k]));
  });
  parallel::for_chunks(from.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      std::size_t k = pts.size() + per * t;
      triangle_samples(from[t], refine,
                       [&](const K::Point_3& p) { d[k++] = std::sqrt(tree.squared_distance(p)); });
    }
  });
  OneSided r;
  for (const double x : d) {
    r.max = std::max(r.max, x);
    r.sum += x;
  }
  r.count = d.size();
  return r;
}

/// The distinct vertices that the triangles use.
template <class Tris>
std::vector<K::Point_3> used_points(const std::vector<Vec<3>>& v, const Tris& tris) {
  std::vector<char> used(v.size(), 0);
  for (const auto& t : tris)
    for (auto i : t) used[i] = 1;
  std::vector<K::Point_3> r;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (used[i]) r.push_back(pt(v[i]));
  return r;
}

}  // namespace

SurfaceDistance boundary_distance(const TetMesh& m, const TriangleSurface& s, int refine) {
  std::vector<Triangle> a, b;
  a.reserve(m.boundary.size());
  for (const auto& f : m.boundary)
    a.emplace_back(pt(m.vertices[f[0]]), pt(m.vertices[f[1]]), pt(m.vertices[f[2]]));
  b.reserve(s.triangles.size());
  for (const auto& t : s.triangles) {
    Triangle tri(pt(s.vertices[t[0]]), pt(s.vertices[t[1]]), pt(s.vertices[t[2]]));
    if (!tri.is_degenerate()) b.push_back(tri);
  }
  if (a.empty()) throw InputError("boundary distance: the mesh has no boundary triangles");
  if (b.empty()) throw InputError("boundary distance: the surface has no proper triangles");
  SurfaceDistance d;
  const OneSided ab = one_sided(used_points(m.vertices, m.boundary), a, b, refine);
  const OneSided ba = one_sided(used_points(s.vertices, s.triangles), b, a, refine);
  d.mesh_to_input = ab.max;
  d.input_to_mesh = ba.max;
  d.mean_mesh_to_input = ab.count ? ab.sum / double(ab.count) : 0;
  d.samples = ab.count + ba.count;
  return d;
}

}  // namespace treemesh::mesh
