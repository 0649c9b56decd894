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

constexpr std::uint32_t kNone = 0xffffffffu;

/// The points sorted, duplicates dropped (counted in `st`).
std::vector<Vec<3>> unique_points(const std::vector<Vec<3>>& points, PointVertexStats& st) {
  std::vector<Vec<3>> pts = points;
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  st.duplicates = points.size() - pts.size();
  return pts;
}

/// The points strictly inside the mesh, each with its cavity cube (side 2 f L, L the longest
/// edge of the tet holding it; info: its number among them).
struct InsidePoints {
  std::vector<Vec<3>> points;
  std::vector<IBox> balls;
};

/// Locate: the tet strictly holding each point; the others (and those on a boundary face) are
/// counted as outside in `st`.
InsidePoints locate_inside_points(const TetMesh& m, const std::vector<Vec<3>>& pts,
                                  const std::vector<std::uint32_t>& all,
                                  const PointVertexParams& params, PointVertexStats& st) {
  std::vector<IBox> tboxes = tet_boxes(m, all);
  std::vector<IBox> pboxes;
  pboxes.reserve(pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) pboxes.push_back(cube_box(pts[i], 0, i));
  // A point on a boundary face (a coordinate near 0 whose opposite face is a boundary face) is
  // skipped: a cavity mesher could not keep that face whole.
  std::vector<std::array<std::uint32_t, 3>> bfaces;
  for (const auto& f : m.boundary) bfaces.push_back(sorted(f));
  std::sort(bfaces.begin(), bfaces.end());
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
  InsidePoints in;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    if (holder[i] == kNone || on_boundary[i]) {
      ++st.outside;
      continue;
    }
    const double r = params.cavity_factor * longest_edge(m, m.cells[holder[i]]);
    in.balls.push_back(cube_box(pts[i], r, static_cast<std::uint32_t>(in.points.size())));
    in.points.push_back(pts[i]);
  }
  return in;
}

/// The removed tets (flag per tet, and their numbers in order) and their boundary (`mesh`, with
/// no vertices of its own).
struct Cavity {
  std::vector<char> removed;
  std::vector<std::uint32_t> tets;
  TetMesh mesh;
};

/// The cavity: every tet whose box meets a point's cube (so a kept tet is farther than f L
/// from every point); its boundary and face-connected components.
Cavity cut_cavity(TetMesh& m, const std::vector<std::uint32_t>& all, std::vector<IBox>& balls,
                  PointVertexStats& st) {
  std::vector<IBox> tboxes = tet_boxes(m, all);  // box_intersection_d reorders its ranges
  Cavity cav;
  cav.removed.assign(m.cells.size(), 0);
  CGAL::box_intersection_d(balls.begin(), balls.end(), tboxes.begin(), tboxes.end(),
                           [&](const IBox&, const IBox& t) { cav.removed[t.info()] = 1; });
  for (std::uint32_t t = 0; t < m.cells.size(); ++t)
    if (cav.removed[t]) cav.tets.push_back(t), cav.mesh.cells.push_back(m.cells[t]);
  cav.mesh.vertices.swap(m.vertices);
  compute_tet_boundary(cav.mesh);
  cav.mesh.cell_region.assign(cav.mesh.cells.size(), 0);
  st.cavity_components = label_tet_regions(cav.mesh);
  cav.mesh.vertices.swap(m.vertices);
  st.cavity_tets = cav.tets.size();
  st.cavity_boundary_triangles = cav.mesh.boundary.size();
  return cav;
}

/// The cavity mesher's PLC: the cavity boundary's vertices (renumbered; `plc_to_mesh` maps
/// them back), then the points.
CavityPlc cavity_plc(const TetMesh& m, const TetMesh& cav, const std::vector<Vec<3>>& inside,
                     std::vector<std::uint32_t>& plc_to_mesh) {
  CavityPlc plc;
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
  plc.points.insert(plc.points.end(), inside.begin(), inside.end());
  return plc;
}

/// The cavity mesher run on the PLC (timed in `st`), its output checked to start with the
/// PLC's points in order.
TetMesh run_cavity_mesher(const PointVertexParams& params, const CavityPlc& plc,
                          PointVertexStats& st) {
  const auto t0 = std::chrono::steady_clock::now();
  TetMesh strip = params.cavity_mesher(plc);
  st.cavity_mesher_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (strip.vertices.size() < plc.points.size())
    throw Error("the cavity mesher dropped input points of the cavity");
  for (std::size_t i = 0; i < plc.points.size(); ++i)
    if (!(strip.vertices[i] == plc.points[i]))
      throw Error("the cavity mesher did not keep the cavity's input points in order");
  return strip;
}

/// Keep the cavity tets whose centroid lies in a removed tet (they never cross the
/// cavity's boundary, so this drops exactly the enclosed pockets): per cavity mesher tet, that
/// removed tet, or kNone.
std::vector<std::uint32_t> filling_tets(const TetMesh& m, const TetMesh& strip,
                                        const std::vector<std::uint32_t>& cav_tets) {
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
  return fill;
}

/// Merge: kept tets, then the cavity mesher's (corner ids mapped back, points and Steiner points
/// new), each in the region of the cavity tet it fills; boundary markers carried over.
void merge_cavity_mesh(TetMesh& m, const TetMesh& strip, const Cavity& cav,
                       const std::vector<std::uint32_t>& fill,
                       const std::vector<std::uint32_t>& plc_to_mesh, PointVertexStats& st) {
  const std::size_t n_corner = plc_to_mesh.size();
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
  for (std::size_t k = 0; k < cav.tets.size(); ++k)
    region_of_removed[cav.tets[k]] = m.cell_region[cav.tets[k]];
  std::size_t w = 0;
  for (std::size_t t = 0; t < m.cells.size(); ++t)
    if (!cav.removed[t]) {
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
}

}  // namespace

void insert_points_as_vertices(TetMesh& m, const std::vector<Vec<3>>& points,
                               const PointVertexParams& params, PointVertexStats* stats_out) {
  if (!(params.cavity_factor >= 0.5))
    throw ParameterError("cavity_factor must be at least 0.5 (got " +
                         std::to_string(params.cavity_factor) + ")");
  PointVertexStats st;
  st.points = points.size();
  const std::vector<Vec<3>> pts = unique_points(points, st);
  std::vector<std::uint32_t> all(m.cells.size());
  for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
  InsidePoints inside = locate_inside_points(m, pts, all, params, st);
  if (inside.points.empty()) {
    if (stats_out) *stats_out = st;
    return;
  }
  const Cavity cav = cut_cavity(m, all, inside.balls, st);
  if (!params.cavity_mesher) throw ParameterError("cavity_mesher is not set");
  std::vector<std::uint32_t> plc_to_mesh;
  const CavityPlc plc = cavity_plc(m, cav.mesh, inside.points, plc_to_mesh);
  const TetMesh strip = run_cavity_mesher(params, plc, st);
  const std::vector<std::uint32_t> fill = filling_tets(m, strip, cav.tets);
  merge_cavity_mesh(m, strip, cav, fill, plc_to_mesh, st);
  compact_vertices(m);
  st.inserted = inside.points.size();
  st.steiner_points = strip.vertices.size() - plc.points.size();
  if (stats_out) *stats_out = st;
}

}  // namespace treemesh::mesh
