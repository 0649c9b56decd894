// Validation of a closed triangle surface (surface_check.h). The combinatorial checks work on
// the 3T half-edges sorted by their undirected edge; the geometric ones use CGAL's filtered
// exact predicates (collinear, orientation, coplanar_orientation, do_intersect) on the double
// coordinates, with the candidate triangle pairs of the self-intersection test taken from
// CGAL's box_self_intersection_d on the triangles' bounding boxes.

#include "treemesh/surface/surface_check.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/geometry/surface_edges.h"

namespace treemesh::mesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = std::array<std::uint32_t, 3>;

// ---------------------------------------------------------------------------------------------
// Message helpers

std::string fmt(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string fmt(const Vec<3>& x) {
  std::string s = "(";
  s += fmt(x[0]);
  s += ", ";
  s += fmt(x[1]);
  s += ", ";
  s += fmt(x[2]);
  s += ")";
  return s;
}

std::string num(std::size_t i) { return std::to_string(i); }

/// "FILE: " or "".
std::string where(const TriangleSurface& s) { return s.source.empty() ? "" : s.source + ": "; }

/// "triangle 12 = (3, 4, 5)"
std::string tri_name(const TriangleSurface& s, std::size_t t) {
  const Triangle& v = s.triangles[t];
  return "triangle " + num(t) + " = (" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + ")";
}

/// "(x, y, z), (x, y, z), (x, y, z)"
std::string tri_corners(const TriangleSurface& s, std::size_t t) {
  const Triangle& v = s.triangles[t];
  return fmt(s.vertices[v[0]]) + ", " + fmt(s.vertices[v[1]]) + ", " + fmt(s.vertices[v[2]]);
}

/// "triangle 12 = (3, 4, 5) at (x, y, z), (x, y, z), (x, y, z)"
std::string tri_full(const TriangleSurface& s, std::size_t t) {
  return tri_name(s, t) + " at " + tri_corners(s, t);
}

/// "vertex 3 at (x, y, z)"
std::string vertex_at(const TriangleSurface& s, std::uint32_t v) {
  return "vertex " + num(v) + " at " + fmt(s.vertices[v]);
}

[[noreturn]] void fail(const TriangleSurface& s, const std::string& what) {
  throw InputError(where(s) + what);
}

Point pt(const Vec<3>& x) { return Point(x[0], x[1], x[2]); }

void check_indices(const TriangleSurface& s) {
  const std::size_t nv = s.vertices.size();
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (s.triangles[t][k] >= nv)
        fail(s, tri_name(s, t) + " references vertex " + num(s.triangles[t][k]) +
                    ", which does not exist (" +
                    (nv == 0 ? std::string("there are no vertices")
                             : "vertices are numbered 0.." + num(nv - 1)) +
                    ")");
}

// ---------------------------------------------------------------------------------------------
// The checks, in the order they are reported

void check_finite(const TriangleSurface& s) {
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = s.triangles[t][k];
      if (!is_finite<3>(s.vertices[v]))
        fail(s, "vertex " + num(v) + " has a non-finite coordinate " + fmt(s.vertices[v]) +
                    " (used by " + tri_name(s, t) + ")");
    }
}

void check_degenerate(const TriangleSurface& s) {
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const Triangle& v = s.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (v[k] == v[(k + 1) % 3])
        fail(s, "degenerate " + tri_name(s, t) + ": vertex " + num(v[k]) +
                    " appears twice (a triangle needs three distinct vertices)");
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = v[k], b = v[(k + 1) % 3];
      if (s.vertices[a] == s.vertices[b])
        fail(s, "degenerate " + tri_name(s, t) + " has zero area: vertices " +
                    num(std::min(a, b)) + " and " + num(std::max(a, b)) +
                    " are at the same point " + fmt(s.vertices[a]) +
                    " (weld vertices with identical coordinates)");
    }
    if (CGAL::collinear(pt(s.vertices[v[0]]), pt(s.vertices[v[1]]), pt(s.vertices[v[2]])))
      fail(s, "degenerate " + tri_name(s, t) + " has zero area: its corners " +
                  tri_corners(s, t) + " are collinear");
  }
}

void check_duplicate_vertices(const TriangleSurface& s) {
  const std::size_t nv = s.vertices.size();
  constexpr auto kUnused = static_cast<std::uint32_t>(-1);
  std::vector<std::uint32_t> first_use(nv, kUnused);  // vertex -> first triangle using it
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (std::uint32_t v : s.triangles[t])
      if (first_use[v] == kUnused) first_use[v] = static_cast<std::uint32_t>(t);
  std::vector<std::uint32_t> used;
  for (std::uint32_t v = 0; v < nv; ++v)
    if (first_use[v] != kUnused) used.push_back(v);
  std::sort(used.begin(), used.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (s.vertices[a] != s.vertices[b]) return s.vertices[a] < s.vertices[b];
    return a < b;
  });
  // Within a run of equal points the indices ascend: the defect is the run whose first index
  // is the smallest, named by its first two indices.
  std::optional<std::pair<std::uint32_t, std::uint32_t>> best;
  for (std::size_t i = 0; i + 1 < used.size(); ++i) {
    if (s.vertices[used[i]] != s.vertices[used[i + 1]]) continue;
    if (i > 0 && s.vertices[used[i - 1]] == s.vertices[used[i]]) continue;  // not a run start
    if (!best || used[i] < best->first) best = std::make_pair(used[i], used[i + 1]);
  }
  if (!best) return;
  const auto [a, b] = *best;
  fail(s, "duplicate vertices " + num(a) + " and " + num(b) + " are both at " +
              fmt(s.vertices[a]) + " and both used (" + num(a) + " by " +
              tri_name(s, first_use[a]) + ", " + num(b) + " by " + tri_name(s, first_use[b]) +
              "): weld vertices with identical coordinates (merge them into one) before meshing");
}

void check_edges(const TriangleSurface& s, const SurfaceEdges& edges) {
  const std::size_t nt = s.triangles.size();
  // Open boundary edges.
  std::size_t boundary = 0;
  for (std::uint32_t g = 0; g < edges.groups(); ++g) boundary += edges.size(g) == 1 ? 1 : 0;
  if (boundary > 0)
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t g = edges.group(t, k);
        if (edges.size(g) != 1) continue;
        const HalfEdge& e = edges.at(g, 0);
        fail(s, "edge (" + num(e.lo) + ", " + num(e.hi) +
                    ") belongs to one triangle only: the surface has a hole (the edge is on " +
                    tri_name(s, t) + ", from " + vertex_at(s, e.lo) + " to " +
                    vertex_at(s, e.hi) + "; " + num(boundary) + " boundary edge" +
                    (boundary == 1 ? "" : "s") + " in all)");
      }
  // Non-manifold edges.
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t g = edges.group(t, k);
      const std::size_t n = edges.size(g);
      if (n <= 2) continue;
      const HalfEdge& e = edges.at(g, 0);
      std::string list;
      for (std::size_t i = 0; i < n && i < 8; ++i)
        list += (i ? ", " : "") + num(edges.at(g, i).tri);
      if (n > 8) list += ", ...";
      fail(s, "non-manifold edge (" + num(e.lo) + ", " + num(e.hi) + ") from " +
                  vertex_at(s, e.lo) + " to " + vertex_at(s, e.hi) + " is shared by " + num(n) +
                  " triangles (" + list +
                  "): a closed surface has exactly two triangles on every edge");
    }
  // Orientation: every edge now has two triangles, which must traverse it in opposite
  // directions.
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t g = edges.group(t, k);
      const HalfEdge& x = edges.at(g, 0);
      const HalfEdge& y = edges.at(g, 1);
      if (x.forward != y.forward) continue;
      const std::uint32_t from = x.forward ? x.lo : x.hi, to = x.forward ? x.hi : x.lo;
      const std::uint32_t other = x.tri == t ? y.tri : x.tri;
      fail(s, "inconsistent orientation: " + tri_name(s, t) + " and " + tri_name(s, other) +
                  " both traverse edge (" + num(x.lo) + ", " + num(x.hi) + ") from vertex " +
                  num(from) + " to vertex " + num(to) + " (at " + fmt(s.vertices[from]) +
                  " and " + fmt(s.vertices[to]) +
                  "): the triangles of a connected piece must all be oriented the same way "
                  "(one of them is flipped)");
    }
}

// ---------------------------------------------------------------------------------------------
// Self-intersections

/// True when triangles i and j (non-degenerate, no duplicate vertices, distinct) intersect
/// other than along the edge or at the vertex they share (see surface_check.h).
bool triangles_intersect(const TriangleSurface& s, std::uint32_t i, std::uint32_t j) {
  const Triangle& a = s.triangles[i];
  const Triangle& b = s.triangles[j];
  int shared = 0, sa[3] = {-1, -1, -1}, sb[3] = {-1, -1, -1};  // sa[k]: slot of a[k] in b
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      if (a[k] == b[l]) {
        sa[k] = l;
        sb[l] = k;
        ++shared;
      }
  const Point pa[3] = {pt(s.vertices[a[0]]), pt(s.vertices[a[1]]), pt(s.vertices[a[2]])};
  const Point pb[3] = {pt(s.vertices[b[0]]), pt(s.vertices[b[1]]), pt(s.vertices[b[2]])};
  switch (shared) {
    case 0:
      return CGAL::do_intersect(Kernel::Triangle_3(pa[0], pa[1], pa[2]),
                                Kernel::Triangle_3(pb[0], pb[1], pb[2]));
    case 1: {
      // The edge opposite the shared vertex in one triangle meets the other triangle.
      int ka = 0, kb = 0;
      while (sa[ka] < 0) ++ka;
      while (sb[kb] < 0) ++kb;
      const Kernel::Segment_3 ea(pa[(ka + 1) % 3], pa[(ka + 2) % 3]);
      const Kernel::Segment_3 eb(pb[(kb + 1) % 3], pb[(kb + 2) % 3]);
      return CGAL::do_intersect(ea, Kernel::Triangle_3(pb[0], pb[1], pb[2])) ||
             CGAL::do_intersect(eb, Kernel::Triangle_3(pa[0], pa[1], pa[2]));
    }
    case 2: {
      // Sharing edge u-w: they overlap when coplanar with the third corners on the same side.
      int ka = 0, kb = 0;
      while (sa[ka] >= 0) ++ka;
      while (sb[kb] >= 0) ++kb;
      const Point& p = pa[ka];
      const Point& q = pb[kb];
      const Point& u = pa[(ka + 1) % 3];
      const Point& w = pa[(ka + 2) % 3];
      return CGAL::orientation(u, w, p, q) == CGAL::COPLANAR &&
             CGAL::coplanar_orientation(u, w, p, q) == CGAL::POSITIVE;
    }
    default:
      return true;  // the same three vertices
  }
}

using TriBox = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;

void check_self_intersections(const TriangleSurface& s) {
  std::vector<TriBox> boxes;
  boxes.reserve(s.triangles.size());
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    double lo[3], hi[3];
    for (int ax = 0; ax < 3; ++ax) {
      lo[ax] = hi[ax] = s.vertices[s.triangles[t][0]][ax];
      for (int k = 1; k < 3; ++k) {
        lo[ax] = std::min(lo[ax], s.vertices[s.triangles[t][k]][ax]);
        hi[ax] = std::max(hi[ax], s.vertices[s.triangles[t][k]][ax]);
      }
    }
    boxes.emplace_back(lo, hi, static_cast<std::uint32_t>(t));
  }
  std::optional<std::pair<std::uint32_t, std::uint32_t>> first;
  // Cutoff 1000 (CGAL's default 10): fewer, longer scans, as in check/conformity.cpp.
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const TriBox& x, const TriBox& y) {
        const std::uint32_t i = std::min(x.info(), y.info()), j = std::max(x.info(), y.info());
        const auto pair = std::make_pair(i, j);
        if (first && !(pair < *first)) return;
        if (triangles_intersect(s, i, j)) first = pair;
      },
      std::ptrdiff_t{1000});
  if (!first) return;
  fail(s, "self-intersection: triangles " + num(first->first) + " and " + num(first->second) +
              " intersect (" + tri_full(s, first->first) + "; " + tri_full(s, first->second) +
              ")");
}

}  // namespace

void check_closed_surface(const TriangleSurface& s) {
  if (s.triangles.empty()) fail(s, "the surface has no triangles");
  check_indices(s);
  check_finite(s);
  check_degenerate(s);
  check_duplicate_vertices(s);
  const SurfaceEdges edges(s);
  check_edges(s, edges);
  check_self_intersections(s);
}

}  // namespace treemesh::mesh
