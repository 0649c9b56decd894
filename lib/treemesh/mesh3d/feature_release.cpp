/// @file feature_release.cpp
#include "treemesh/mesh3d/feature_release.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include "treemesh/check/quality.h"
#include "treemesh/core/parallel.h"

namespace treemesh::mesh {

namespace {

constexpr std::uint32_t kNoVertex = 0xffffffffu;

void add_problem(FeatureMatchStats& st, std::string what, const Vec<3>& where) {
  ++st.problem_count;
  if (st.problems.size() < 100) st.problems.push_back({std::move(what), where});
}

}  // namespace

std::vector<std::uint32_t> release_features(const TetMesh& m, FeatureConstraints& fc,
                                            double min_dihedral, double max_dihedral,
                                            FeatureMatchStats& stats,
                                            FeatureReleaseStats& release) {
  // The tets with a feature vertex outside the range (in parallel: the extremes are the cost;
  // a tet without a corner or curve vertex is never a candidate, so its extremes are not
  // needed: fandisk at 1.6M tets, one thread, 0.18 -> 0.03 s), then their feature vertices.
  std::vector<char> bad(m.cells.size(), 0);
  parallel::for_chunks(m.cells.size(), 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t) {
      const auto& c = m.cells[t];
      bool feature = false;
      for (auto v : c) feature = feature || fc.curve_of(v) >= 0 || fc.is_corner(v);
      if (!feature) continue;
      const auto& x = m.vertices;
      const auto [lo, hi] = dihedral_extremes(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
      bad[t] = lo < min_dihedral || hi > max_dihedral;
    }
  });
  // One vertex a tet: a feature vertex of its worst edge (the dihedral angle farthest out of
  // the range; on pipe's rims the 171-degree angle of a tet under a flat boundary triangle is at
  // the edge from the curve vertex at the triangle's obtuse corner), else the tet's first
  // curve vertex, else its first corner (a corner is released last).
  static constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::vector<std::uint32_t> candidates;
  for (std::size_t t = 0; t < m.cells.size(); ++t) {
    if (!bad[t]) continue;
    const auto& c = m.cells[t];
    const auto& x = m.vertices;
    const auto a = dihedral_angles(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
    int worst = 0;
    double out = -1;
    for (int e = 0; e < 6; ++e) {
      const double by = std::max(min_dihedral - a[e], a[e] - max_dihedral);
      if (by > out) out = by, worst = e;
    }
    std::uint32_t pick = kNoVertex;
    for (int i : kEdge[worst])  // a curve vertex of the worst edge first, then a corner
      if (fc.curve_of(c[i]) >= 0 && pick == kNoVertex) pick = c[i];
    for (int i : kEdge[worst])
      if (fc.is_corner(c[i]) && pick == kNoVertex) pick = c[i];
    for (auto v : c)
      if (fc.curve_of(v) >= 0 && pick == kNoVertex) pick = v;
    for (auto v : c)
      if (fc.is_corner(v) && pick == kNoVertex) pick = v;
    if (pick != kNoVertex) candidates.push_back(pick);
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  if (candidates.empty()) return {};

  // Each candidate's boundary triangles vote with their groups (the matching's markers).
  std::vector<std::map<int, int>> votes(candidates.size());
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    for (auto v : m.boundary[b]) {
      const auto it = std::lower_bound(candidates.begin(), candidates.end(), v);
      if (it != candidates.end() && *it == v && b < m.boundary_marker.size())
        ++votes[static_cast<std::size_t>(it - candidates.begin())][m.boundary_marker[b]];
    }
  std::vector<std::uint32_t> released;
  char buf[160];
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::uint32_t v = candidates[k];
    if (votes[k].empty()) {  // not on the boundary (a curve vertex always is)
      ++release.kept;
      continue;
    }
    int group = votes[k].begin()->first, most = 0;  // the most votes; the smaller tag on a tie
    for (const auto& [g, n] : votes[k])
      if (n > most) group = g, most = n;
    const bool corner = fc.is_corner(v);
    const bool was_matched = fc.curve_matched(fc.curve_of(v));  // (release clears it)
    const int curve = fc.release(v, group);
    released.push_back(v);
    if (corner) {
      ++release.corners;
      if (stats.corners_matched > 0) --stats.corners_matched;
      add_problem(stats, "corner: released, a tet at it stayed outside the proven dihedral range",
                  m.vertices[v]);
      // Its curves end nowhere now: they count as missed too.
      for (int c : fc.unmatch_curves_ending_at(m.vertices[v])) {
        ++release.curves;
        if (stats.curves_matched > 0) --stats.curves_matched;
        std::snprintf(buf, sizeof buf, "curve %d: its end corner was released", c);
        add_problem(stats, buf, m.vertices[v]);
      }
      continue;
    }
    ++release.curve_vertices;
    if (was_matched) {
      ++release.curves;
      if (stats.curves_matched > 0) --stats.curves_matched;
      std::snprintf(buf, sizeof buf,
                    "curve %d: released, a tet on it stayed outside the proven dihedral range",
                    curve);
      add_problem(stats, buf, m.vertices[v]);
    }
  }
  if (!released.empty()) ++release.rounds;
  return released;
}

}  // namespace treemesh::mesh
