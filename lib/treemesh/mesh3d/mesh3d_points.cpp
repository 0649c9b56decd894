// The 3D mesher for point sets (mesh3d_points.h).
#include "treemesh/mesh3d/mesh3d_points.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/geometry/coordinate_range.h"

namespace treemesh::mesh {

TriangleSurface enlarged_box_surface(const std::vector<Vec<3>>& points, double margin) {
  if (points.empty()) throw InputError("the point set is empty: nothing to mesh");
  if (!(margin > 0)) throw ParameterError("the box margin must be positive");
  check_coordinate_range(points, "point");
  Box<3> b{points[0], points[0]};
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], points[i][a]);
      b.hi[a] = std::max(b.hi[a], points[i][a]);
    }
  }
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, b.hi[a] - b.lo[a]);
  // A single point (or all equal) still gets a box: a unit one around it.
  const double g = extent > 0 ? margin * extent : 0.5;
  for (int a = 0; a < 3; ++a) b.lo[a] -= g, b.hi[a] += g;
  // Snap the sides outward to multiples of the default finest side (a power of two, so the
  // octree's cell faces fall on them: mesh3d.cpp puts the root's corner on that grid), until
  // the snapped box's own default side is the one snapped to.
  int rounds = 0;
  for (double h = 0;; ++rounds) {
    if (rounds > 64)  // converges in a few rounds inside the coordinate range
      throw Error("the point box's grid did not settle (a bug; please report)");
    double e = 0;
    for (int a = 0; a < 3; ++a) e = std::max(e, b.hi[a] - b.lo[a]);
    const double want = finest_side_for(e / kDefaultCellsAcross);
    if (want == h) break;
    h = want;
    for (int a = 0; a < 3; ++a)
      b.lo[a] = std::floor(b.lo[a] / h) * h, b.hi[a] = std::ceil(b.hi[a] / h) * h;
  }
  TriangleSurface s;
  for (int k = 0; k < 8; ++k)  // corner k: bit a set = the high side of axis a
    s.vertices.push_back(
        {k & 1 ? b.hi[0] : b.lo[0], k & 2 ? b.hi[1] : b.lo[1], k & 4 ? b.hi[2] : b.lo[2]});
  // Each side as two triangles, outward (right-hand rule).
  const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    const auto* q = quads[f];
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
    s.triangle_tag.push_back(f);
    s.triangle_tag.push_back(f);
  }
  s.tag_names = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  s.source = "enlarged bounding box";
  return s;
}

TetMesh mesh_points(const std::vector<Vec<3>>& points, const TriangleSurface* domain,
                    const PointMesh3dParams& params, PointMesh3dStats* stats_out) {
  PointMesh3dStats st;
  const TriangleSurface box =
      domain ? TriangleSurface{} : enlarged_box_surface(points, params.margin);
  const TriangleSurface& surface = domain ? *domain : box;
  Mesh3dParams mp = params.mesh;
  mp.refine_points = points;
  mp.smooth = false;  // after the points are in (below), so that the cavity is smoothed too
  TetMesh m = mesh_surface(surface, mp, &st.mesh);
  TetSmoothParams sp = params.mesh.smoothing;
  if (params.points_as_vertices) {
    if (mp.progress) mp.progress({"points", 0, points.size()});
    const auto t0 = std::chrono::steady_clock::now();
    insert_points_as_vertices(m, points, params.vertices, &st.vertices);
    st.vertices_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Smoothing moves only the cavity's own vertices: the inserted points stay where they are,
    // and so does every vertex of a template tet (TetGen's tets come last), which keeps the
    // template tets' proven range.
    if (params.mesh.smooth) {
      std::vector<Vec<3>> sorted_points = points;
      std::sort(sorted_points.begin(), sorted_points.end());
      std::vector<char> fix(m.vertices.size(), 0);
      const std::size_t n_template = m.cells.size() - st.vertices.strip_tets;
      for (std::size_t c = 0; c < n_template; ++c)
        for (auto v : m.cells[c]) fix[v] = 1;
      for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
        if (fix[v] || std::binary_search(sorted_points.begin(), sorted_points.end(), m.vertices[v]))
          sp.fixed.push_back(v);
    }
  }
  if (params.mesh.smooth) {
    if (!sp.progress) sp.progress = mp.progress;
    smooth_tets(m, &surface, nullptr, sp, &st.mesh.smooth);
  }
  if (stats_out) *stats_out = st;
  return m;
}

}  // namespace treemesh::mesh
