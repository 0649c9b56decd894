// Points as mesh vertices: template tets near the points replaced by a cavity mesh
// (point_vertices.h).
#include "treemesh/mesh3d/point_vertices.h"

#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/geometry/tet_boundary.h"
#include "treemesh/mesh3d/tet_regions.h"

namespace treemesh::mesh {

namespace {

using IBox = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;

IBox cube_box(const Vec<3>& p, double r, std::uint32_t info) {
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = p[a] - r, hi[a] = p[a] + r;
  return IBox(lo, hi, info);
}

std::vector<IBox> tet_boxes(const TetMesh& m, const std::vector<std::uint32_t>& tets) {
  std::vector<IBox> boxes;
  boxes.reserve(tets.size());
  for (auto t : tets) {
    const auto& c = m.cells[t];
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = hi[a] = m.vertices[c[0]][a];
      for (int k = 1; k < 4; ++k) {
        lo[a] = std::min(lo[a], m.vertices[c[k]][a]);
        hi[a] = std::max(hi[a], m.vertices[c[k]][a]);
      }
    }
    boxes.emplace_back(lo, hi, t);
  }
  return boxes;
}

/// The barycentric coordinates of p in tet c (each as a fraction of the volume; nothing when the
/// tet is degenerate).
bool barycentric(const TetMesh& m, const TetMesh::Cell& c, const Vec<3>& p, double b[4]) {
  const auto& v = m.vertices;
  const double vol = volume6(v[c[0]], v[c[1]], v[c[2]], v[c[3]]);
  if (!(vol > 0)) return false;
  b[0] = volume6(p, v[c[1]], v[c[2]], v[c[3]]) / vol;
  b[1] = volume6(v[c[0]], p, v[c[2]], v[c[3]]) / vol;
  b[2] = volume6(v[c[0]], v[c[1]], p, v[c[3]]) / vol;
  b[3] = volume6(v[c[0]], v[c[1]], v[c[2]], p) / vol;
  return true;
}

/// Is p in the closed tet c, up to tol (each barycentric coordinate >= -tol)?
bool in_tet(const TetMesh& m, const TetMesh::Cell& c, const Vec<3>& p, double tol) {
  double b[4];
  if (!barycentric(m, c, p, b)) return false;
  return b[0] >= -tol && b[1] >= -tol && b[2] >= -tol && b[3] >= -tol;
}

double longest_edge(const TetMesh& m, const TetMesh::Cell& c) {
  double l = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      l = std::max(l, squared_distance<3>(m.vertices[c[i]], m.vertices[c[j]]));
  return std::sqrt(l);
}

Vec<3> centroid(const TetMesh& m, const TetMesh::Cell& c) {
  Vec<3> g{0, 0, 0};
  for (auto v : c)
    for (int a = 0; a < 3; ++a) g[a] += 0.25 * m.vertices[v][a];
  return g;
}

std::array<std::uint32_t, 3> sorted(std::array<std::uint32_t, 3> f) {
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

void insert_points_as_vertices(TetMesh& m, const std::vector<Vec<3>>& points,
                               const PointVertexParams& params, PointVertexStats* stats_out) {
  if (!(params.cavity_factor >= 0.5))
    throw ParameterError("cavity_factor must be at least 0.5 (got " +
                         std::to_string(params.cavity_factor) + ")");
  PointVertexStats st;
  st.points = points.size();
  std::vector<Vec<3>> pts = points;
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  st.duplicates = points.size() - pts.size();

  // Locate: the tet strictly holding each point.
  std::vector<std::uint32_t> all(m.cells.size());
  for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
  std::vector<IBox> tboxes = tet_boxes(m, all);
  std::vector<IBox> pboxes;
  pboxes.reserve(pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) pboxes.push_back(cube_box(pts[i], 0, i));
  // A point on a boundary face (a coordinate near 0 whose opposite face is a boundary face) is
  // skipped: a cavity mesher could not keep that face whole.
  std::vector<std::array<std::uint32_t, 3>> bfaces;
  for (const auto& f : m.boundary) bfaces.push_back(sorted(f));
  std::sort(bfaces.begin(), bfaces.end());
  constexpr std::uint32_t kNone = 0xffffffffu;
  constexpr double kOn = 1e-9;
  std::vector<std::uint32_t> holder(pts.size(), kNone);
  std::vector<char> on_boundary(pts.size(), 0);
  CGAL::box_intersection_d(
      pboxes.begin(), pboxes.end(), tboxes.begin(), tboxes.end(),
      [&](const IBox& pb, const IBox& tb) {
        const auto i = pb.info();
        const auto& c = m.cells[tb.info()];
        double b[4];
        if (!barycentric(m, c, pts[i], b)) return;
        for (int k = 0; k < 4; ++k)
          if (b[k] < -kOn) return;
        if (holder[i] == kNone) holder[i] = tb.info();
        for (int k = 0; k < 4; ++k) {
          if (b[k] > kOn) continue;
          const auto f = sorted({c[(k + 1) % 4], c[(k + 2) % 4], c[(k + 3) % 4]});
          if (std::binary_search(bfaces.begin(), bfaces.end(), f)) on_boundary[i] = 1;
        }
      });
  std::vector<Vec<3>> inside;
  std::vector<IBox> balls;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    if (holder[i] == kNone || on_boundary[i]) {
      ++st.outside;
      continue;
    }
    const double r = params.cavity_factor * longest_edge(m, m.cells[holder[i]]);
    balls.push_back(cube_box(pts[i], r, static_cast<std::uint32_t>(inside.size())));
    inside.push_back(pts[i]);
  }
  if (inside.empty()) {
    if (stats_out) *stats_out = st;
    return;
  }

  // The cavity: every tet whose box meets a point's cube (so a kept tet is farther than f L
  // from every point); its boundary and face-connected components.
  tboxes = tet_boxes(m, all);  // box_intersection_d reorders its ranges
  std::vector<char> removed(m.cells.size(), 0);
  CGAL::box_intersection_d(balls.begin(), balls.end(), tboxes.begin(), tboxes.end(),
                           [&](const IBox&, const IBox& t) { removed[t.info()] = 1; });
  TetMesh cav;
  std::vector<std::uint32_t> cav_tets;
  for (std::uint32_t t = 0; t < m.cells.size(); ++t)
    if (removed[t]) cav_tets.push_back(t), cav.cells.push_back(m.cells[t]);
  cav.vertices.swap(m.vertices);
  compute_tet_boundary(cav);
  cav.cell_region.assign(cav.cells.size(), 0);
  st.cavity_components = label_tet_regions(cav);
  cav.vertices.swap(m.vertices);
  st.cavity_tets = cav_tets.size();
  st.cavity_boundary_triangles = cav.boundary.size();

  // The cavity mesher on the PLC: the cavity boundary's vertices (renumbered), then the points.
  if (!params.cavity_mesher) throw ParameterError("cavity_mesher is not set");
  CavityPlc plc;
  std::vector<std::uint32_t> plc_to_mesh;
  std::map<std::uint32_t, std::uint32_t> mesh_to_plc;
  for (const auto& f : cav.boundary) {
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      auto [it, fresh] =
          mesh_to_plc.try_emplace(f[k], static_cast<std::uint32_t>(plc_to_mesh.size()));
      if (fresh) plc_to_mesh.push_back(f[k]), plc.points.push_back(m.vertices[f[k]]);
      tri[k] = it->second;
    }
    plc.triangles.push_back(tri);
  }
  const std::size_t n_corner = plc.points.size();
  plc.points.insert(plc.points.end(), inside.begin(), inside.end());
  const auto t0 = std::chrono::steady_clock::now();
  const TetMesh strip = params.cavity_mesher(plc);
  st.cavity_mesher_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (strip.vertices.size() < plc.points.size())
    throw Error("the cavity mesher dropped input points of the cavity");
  for (std::size_t i = 0; i < plc.points.size(); ++i)
    if (!(strip.vertices[i] == plc.points[i]))
      throw Error("the cavity mesher did not keep the cavity's input points in order");

  // Keep the cavity tets whose centroid lies in a removed tet (they never cross the
  // cavity's boundary, so this drops exactly the enclosed pockets); region of that cavity tet.
  std::vector<IBox> cboxes;
  for (std::uint32_t t = 0; t < strip.cells.size(); ++t) {
    cboxes.push_back(cube_box(centroid(strip, strip.cells[t]), 0, t));
  }
  std::vector<IBox> rboxes = tet_boxes(m, cav_tets);
  std::vector<std::uint32_t> fill(strip.cells.size(), kNone);
  CGAL::box_intersection_d(cboxes.begin(), cboxes.end(), rboxes.begin(), rboxes.end(),
                           [&](const IBox& c, const IBox& t) {
                             if (fill[c.info()] != kNone) return;
                             const Vec<3> g = centroid(strip, strip.cells[c.info()]);
                             if (in_tet(m, m.cells[t.info()], g, 1e-12)) fill[c.info()] = t.info();
                           });

  // Merge: kept tets, then the cavity mesher's (corner ids mapped back, points and Steiner points new).
  std::map<std::array<std::uint32_t, 3>, int> marker;
  for (std::size_t k = 0; k < m.boundary.size(); ++k)
    marker[sorted(m.boundary[k])] = m.boundary_marker[k];
  std::vector<std::uint32_t> to(strip.vertices.size());
  for (std::size_t i = 0; i < strip.vertices.size(); ++i) {
    if (i < n_corner) {
      to[i] = plc_to_mesh[i];
    } else {
      to[i] = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(strip.vertices[i]);
    }
  }
  std::vector<int> region_of_removed(m.cells.size(), 0);
  for (std::size_t k = 0; k < cav_tets.size(); ++k)
    region_of_removed[cav_tets[k]] = m.cell_region[cav_tets[k]];
  std::size_t w = 0;
  for (std::size_t t = 0; t < m.cells.size(); ++t)
    if (!removed[t]) {
      m.cells[w] = m.cells[t];
      m.cell_region[w++] = m.cell_region[t];
    }
  m.cells.resize(w);
  m.cell_region.resize(w);
  for (std::uint32_t t = 0; t < strip.cells.size(); ++t) {
    if (fill[t] == kNone) continue;
    TetMesh::Cell c;
    for (int k = 0; k < 4; ++k) c[k] = to[strip.cells[t][k]];
    m.cells.push_back(c);
    m.cell_region.push_back(region_of_removed[fill[t]]);
    ++st.strip_tets;
  }
  compute_tet_boundary(m);
  for (std::size_t k = 0; k < m.boundary.size(); ++k) {
    const auto it = marker.find(sorted(m.boundary[k]));
    m.boundary_marker[k] = it == marker.end() ? 0 : it->second;
  }
  compact_vertices(m);
  st.inserted = inside.size();
  st.steiner_points = strip.vertices.size() - plc.points.size();
  if (stats_out) *stats_out = st;
}

}  // namespace treemesh::mesh
