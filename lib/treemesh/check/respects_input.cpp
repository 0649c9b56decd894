// Respects-input check of a triangle mesh against its PSLG (respects_input.h).
#include "treemesh/check/respects_input.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <span>
#include <sstream>
#include <vector>

namespace treemesh::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_2 pt(const Vec<2>& v) { return {v[0], v[1]}; }

std::string fmt(const Vec<2>& v) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << v[0] << ", " << v[1] << ")";
  return s.str();
}

}  // namespace

tree::Validation respects_input(const TriMesh& m, const Pslg& input,
                                const RespectsInputParams& params) {
  // Exact coordinates of the input vertices -> the first mesh vertex there (one pass over the
  // mesh vertices; a map of the few input vertices, not of the whole mesh).
  std::map<std::pair<double, double>, long long> at;
  for (const auto& v : input.vertices) at.emplace(std::pair{v[0], v[1]}, -1);
  for (std::uint32_t i = 0; i < m.vertices.size(); ++i) {
    auto it = at.find({m.vertices[i][0], m.vertices[i][1]});
    if (it != at.end() && it->second < 0) it->second = i;
  }
  auto find = [&](const Vec<2>& v) -> long long {
    auto it = at.find({v[0], v[1]});
    return it == at.end() ? -1 : it->second;
  };
  // Vertex adjacency from the triangles, compressed rows: the sorted distinct neighbours of v
  // are nbr[start[v], end[v]).
  const std::size_t nv = m.vertices.size();
  std::vector<std::size_t> start(nv + 1, 0), end(nv);
  for (const auto& c : m.cells)
    for (auto v : c) start[v + 1] += 2;
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> nbr(start[nv]);
  for (std::size_t v = 0; v < nv; ++v) end[v] = start[v];
  for (const auto& c : m.cells)
    for (int i = 0; i < 3; ++i) {
      nbr[end[c[i]]++] = c[(i + 1) % 3];
      nbr[end[c[(i + 1) % 3]]++] = c[i];
    }
  for (std::size_t v = 0; v < nv; ++v) {
    auto* b = nbr.data() + start[v];
    std::sort(b, nbr.data() + end[v]);
    end[v] = start[v] + (std::unique(b, nbr.data() + end[v]) - b);
  }
  auto adj = [&](std::uint32_t v) {
    return std::span<const std::uint32_t>(nbr.data() + start[v], end[v] - start[v]);
  };
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& c : m.cells)
    for (auto v : c) used[v] = 1;

  // Is p in (or on) a mesh triangle? Brute force: only asked for input elements not meshed.
  auto in_mesh = [&](const Vec<2>& p) {
    const K::Point_2 q = pt(p);
    for (const auto& c : m.cells) {
      const K::Point_2 x = pt(m.vertices[c[0]]), y = pt(m.vertices[c[1]]), z = pt(m.vertices[c[2]]);
      if (CGAL::orientation(x, y, q) != CGAL::RIGHT_TURN &&
          CGAL::orientation(y, z, q) != CGAL::RIGHT_TURN &&
          CGAL::orientation(z, x, q) != CGAL::RIGHT_TURN)
        return true;
    }
    return false;
  };
  auto meshed = [&](long long v) { return v >= 0 && used[v]; };

  for (std::size_t i = 0; i < input.vertices.size(); ++i) {
    if (meshed(find(input.vertices[i]))) continue;
    if (params.ignore_outside && !in_mesh(input.vertices[i])) continue;
    return {false, "input vertex " + std::to_string(i + 1) + " at " + fmt(input.vertices[i]) +
                       " is not a vertex of the mesh"};
  }
  for (std::size_t s = 0; s < input.segments.size(); ++s) {
    const Vec<2>& a = input.vertices[input.segments[s][0]];
    const Vec<2>& b = input.vertices[input.segments[s][1]];
    const long long va = find(a), vb = find(b);
    if (!meshed(va) || !meshed(vb)) {
      const Vec<2> mid{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
      if (params.ignore_outside && !in_mesh(mid)) continue;
      return {false, "input segment " + std::to_string(s + 1) + " " + fmt(a) + " - " + fmt(b) +
                         " has an endpoint that is not a mesh vertex"};
    }
    // Walk from a to b along mesh edges on the segment, strictly approaching b.
    const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
    const double tol2 = kOnSegmentTolerance * kOnSegmentTolerance * len2;
    auto param = [&](const Vec<2>& p) { return ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2; };
    std::uint32_t cur = static_cast<std::uint32_t>(va);
    std::size_t steps = 0;
    while (cur != static_cast<std::uint32_t>(vb)) {
      long long next = -1;
      const double tc = param(m.vertices[cur]);
      for (std::uint32_t w : adj(cur)) {
        if (w == static_cast<std::uint32_t>(vb)) {
          next = w;
          break;
        }
        // On the segment (within the tolerance) and strictly closer to b than cur.
        const Vec<2>& pw = m.vertices[w];
        const double tw = param(pw);
        if (!(tw > tc && tw < 1)) continue;
        const double ex = a[0] + tw * dx - pw[0], ey = a[1] + tw * dy - pw[1];
        if (ex * ex + ey * ey <= tol2) {
          next = w;
          break;
        }
      }
      if (next < 0 || ++steps > m.vertices.size())
        return {false, "input segment " + std::to_string(s + 1) + " " + fmt(a) + " - " + fmt(b) +
                           " is not covered by mesh edges (the chain stops at " +
                           fmt(m.vertices[cur]) + ")"};
      cur = static_cast<std::uint32_t>(next);
    }
  }
  return {};
}

}  // namespace treemesh::mesh
