// Feature edges, corners and curves of a closed surface (surface_features.h).
#include "treemesh/surface/surface_features.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "treemesh/core/error.h"
#include "treemesh/geometry/surface_edges.h"

namespace treemesh::mesh {

namespace {

using V3 = Vec<3>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }
double degrees(double rad) { return rad * 180 / std::numbers::pi; }

/// The angle between u and v in degrees (atan2: accurate near 0 and 180).
double angle_between(const V3& u, const V3& v) {
  return degrees(std::atan2(norm(cross(u, v)), dot(u, v)));
}

V3 normal(const TriangleSurface& s, std::uint32_t t) {
  const auto& c = s.triangles[t];
  return cross(sub(s.vertices[c[1]], s.vertices[c[0]]), sub(s.vertices[c[2]], s.vertices[c[0]]));
}

/// +1 when component c's normals point out of the solid, -1 when into it: the side of a point
/// just off its largest triangle along the normal.
std::vector<int> outward_sign(const TriangleSurface& s, const SurfaceIndex& index,
                              const std::vector<int>& comp) {
  const int nc = comp.empty() ? 0 : *std::max_element(comp.begin(), comp.end()) + 1;
  std::vector<std::uint32_t> largest(nc, 0);
  std::vector<double> area(nc, -1);
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    const double a = norm(normal(s, t));
    if (a > area[comp[t]]) area[comp[t]] = a, largest[comp[t]] = t;
  }
  const Box<3> bb = index.bbox();
  double diag = 0;
  for (int k = 0; k < 3; ++k) diag += (bb.hi[k] - bb.lo[k]) * (bb.hi[k] - bb.lo[k]);
  diag = std::sqrt(diag);
  std::vector<int> sign(nc, 1);
  for (int c = 0; c < nc; ++c) {
    const auto& tri = s.triangles[largest[c]];
    const V3 n = normal(s, largest[c]);
    const double ln = norm(n);
    V3 g{0, 0, 0};
    for (auto v : tri)
      for (int k = 0; k < 3; ++k) g[k] += s.vertices[v][k] / 3;
    // A step small against the triangle (its inradius is about sqrt(area)/2).
    const double step = std::min(1e-3 * std::sqrt(ln), 1e-6 * diag);
    V3 p;
    for (int k = 0; k < 3; ++k) p[k] = g[k] + step * n[k] / ln;
    sign[c] = index.side(p) > 0 ? -1 : 1;
  }
  return sign;
}

/// The interior dihedral angle at the edge (a, b) between triangles t0 and t1, given the sign
/// that makes t0's normal outward.
double interior_dihedral(const TriangleSurface& s, std::uint32_t t0, std::uint32_t t1, int out) {
  const V3 n0 = normal(s, t0), n1 = normal(s, t1);
  const double turn = angle_between(n0, n1);
  // Convex when t1's far corner lies below t0's plane (against its outward normal).
  std::uint32_t far = s.triangles[t1][0];
  for (auto v : s.triangles[t1])
    if (v != s.triangles[t0][0] && v != s.triangles[t0][1] && v != s.triangles[t0][2]) far = v;
  const double h = out * dot(n0, sub(s.vertices[far], s.vertices[s.triangles[t0][0]]));
  return h <= 0 ? 180 - turn : 180 + turn;
}

/// Feature edges from the three rules, sorted by (a, b).
std::vector<FeatureEdge> find_edges(const TriangleSurface& s, const SurfaceIndex& index,
                                    const FeatureParams& p, SurfaceFeatures& f) {
  const SurfaceEdges edges(s);
  const std::vector<int> comp = components(s);
  const std::vector<int> out = outward_sign(s, index, comp);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> user;
  for (const auto& e : p.user_edges) user.emplace_back(std::min(e[0], e[1]), std::max(e[0], e[1]));
  std::sort(user.begin(), user.end());
  std::vector<char> user_found(user.size(), 0);
  std::vector<FeatureEdge> result;
  for (std::uint32_t g = 0; g < edges.groups(); ++g) {
    if (edges.size(g) != 2) continue;
    const HalfEdge& x = edges.at(g, 0);
    const HalfEdge& y = edges.at(g, 1);
    FeatureEdge e{x.lo, x.hi, x.tri, y.tri};
    const auto tags = [&](std::uint32_t t) {
      return t < s.triangle_tag.size() ? s.triangle_tag[t] : 0;
    };
    e.group_border = tags(x.tri) != tags(y.tri);
    const auto u = std::lower_bound(user.begin(), user.end(), std::make_pair(x.lo, x.hi));
    e.user = u != user.end() && *u == std::make_pair(x.lo, x.hi);
    if (e.user) user_found[u - user.begin()] = 1;
    e.dihedral = interior_dihedral(s, x.tri, y.tri, out[comp[x.tri]]);
    const bool crease = p.feature_angle > 0 && std::abs(180 - e.dihedral) > p.feature_angle;
    if (!(crease || e.group_border || e.user)) continue;
    f.crease_edges += crease;
    f.group_border_edges += e.group_border;
    f.user_edges += e.user;
    result.push_back(e);
  }
  for (std::size_t i = 0; i < user.size(); ++i)
    if (!user_found[i])
      throw ParameterError("user_edges: (" + std::to_string(user[i].first) + ", " +
                           std::to_string(user[i].second) +
                           ") is not an edge of two triangles of the surface");
  std::sort(result.begin(), result.end(), [](const FeatureEdge& l, const FeatureEdge& r) {
    return std::pair(l.a, l.b) < std::pair(r.a, r.b);
  });
  return result;
}

/// Vertex -> its feature edges (CSR).
struct Incidence {
  std::vector<std::uint32_t> begin, edge;
  Incidence(std::size_t nv, const std::vector<FeatureEdge>& e)
      : begin(nv + 1, 0), edge(2 * e.size()) {
    for (const auto& x : e) ++begin[x.a + 1], ++begin[x.b + 1];
    for (std::size_t v = 0; v < nv; ++v) begin[v + 1] += begin[v];
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (std::uint32_t i = 0; i < e.size(); ++i) edge[fill[e[i].a]++] = i, edge[fill[e[i].b]++] = i;
  }
  std::uint32_t degree(std::uint32_t v) const { return begin[v + 1] - begin[v]; }
};

std::uint32_t other_end(const FeatureEdge& e, std::uint32_t v) { return e.a == v ? e.b : e.a; }

/// Corners: degree 1, degree >= 3, or a kink (two edges turning by more than the angle).
std::vector<std::uint32_t> find_corners(const TriangleSurface& s, const std::vector<FeatureEdge>& e,
                                        const Incidence& inc, double feature_angle) {
  std::vector<std::uint32_t> corners;
  for (std::uint32_t v = 0; v < s.vertices.size(); ++v) {
    const std::uint32_t d = inc.degree(v);
    if (d == 0 || d == 2) {
      if (d == 2 && feature_angle > 0) {
        const FeatureEdge& e0 = e[inc.edge[inc.begin[v]]];
        const FeatureEdge& e1 = e[inc.edge[inc.begin[v] + 1]];
        const V3 in = sub(s.vertices[v], s.vertices[other_end(e0, v)]);
        const V3 out = sub(s.vertices[other_end(e1, v)], s.vertices[v]);
        if (angle_between(in, out) > feature_angle) corners.push_back(v);
      }
      continue;
    }
    corners.push_back(v);
  }
  return corners;
}

/// Walks from vertex v along edge `first` until a corner (or back to the start of a loop).
FeatureCurve trace(const std::vector<FeatureEdge>& e, const Incidence& inc,
                   const std::vector<char>& is_corner, std::vector<char>& used, std::uint32_t v,
                   std::uint32_t first) {
  FeatureCurve c;
  c.vertices.push_back(v);
  std::uint32_t edge = first;
  for (;;) {
    used[edge] = 1;
    c.edges.push_back(edge);
    v = other_end(e[edge], v);
    c.vertices.push_back(v);
    if (is_corner[v] || v == c.vertices.front()) break;
    std::uint32_t next = edge;
    for (std::uint32_t k = inc.begin[v]; k < inc.begin[v + 1]; ++k)
      if (!used[inc.edge[k]]) next = inc.edge[k];
    if (next == edge) break;
    edge = next;
  }
  c.closed = !is_corner[c.vertices.front()] && c.vertices.front() == c.vertices.back();
  return c;
}

}  // namespace

SurfaceFeatures detect_features(const TriangleSurface& s, const SurfaceIndex& index,
                                const FeatureParams& params) {
  if (!(params.feature_angle >= 0 && params.feature_angle < 180))
    throw ParameterError("feature_angle must be in [0, 180) degrees (got " +
                         std::to_string(params.feature_angle) + ")");
  SurfaceFeatures f;
  f.edges = find_edges(s, index, params, f);
  const Incidence inc(s.vertices.size(), f.edges);
  f.corners = find_corners(s, f.edges, inc, params.feature_angle);
  std::vector<char> is_corner(s.vertices.size(), 0), used(f.edges.size(), 0);
  for (auto v : f.corners) is_corner[v] = 1;
  for (auto v : f.corners)
    for (std::uint32_t k = inc.begin[v]; k < inc.begin[v + 1]; ++k)
      if (!used[inc.edge[k]])
        f.curves.push_back(trace(f.edges, inc, is_corner, used, v, inc.edge[k]));
  for (std::uint32_t i = 0; i < f.edges.size(); ++i)
    if (!used[i]) f.curves.push_back(trace(f.edges, inc, is_corner, used, f.edges[i].a, i));
  for (const auto& e : f.edges) {
    f.sharpest_convex = std::min(f.sharpest_convex, e.dihedral);
    f.sharpest_concave = std::max(f.sharpest_concave, e.dihedral);
  }
  return f;
}

}  // namespace treemesh::mesh
