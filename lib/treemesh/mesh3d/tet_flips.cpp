// 2-3 and 3-2 flips (tet_flips.h).
#include "treemesh/mesh3d/tet_flips.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"

namespace treemesh::mesh {

namespace {

using Tet = std::array<std::uint32_t, 4>;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

double orient(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& d) {
  const double u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
  const double v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
  const double w0 = d[0] - a[0], w1 = d[1] - a[1], w2 = d[2] - a[2];
  return u0 * (v1 * w2 - v2 * w1) - u1 * (v0 * w2 - v2 * w0) + u2 * (v0 * w1 - v1 * w0);
}

int sign(double x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }

/// The smallest and largest dihedral angle of tet t of m.
std::pair<double, double> dihedral_range(const TetMesh& m, const Tet& t) {
  return dihedral_extremes(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]);
}

/// q = min(min dihedral / min_target, (180 - max dihedral) / (180 - max_target)).
double quality_of(const TetMesh& m, const TetFlipParams& p, const Tet& t) {
  const auto [lo, hi] = dihedral_range(m, t);
  return std::min(lo / p.min_target, (180 - hi) / (180 - p.max_target));
}

bool is_active(const TetFlipParams& p, std::uint32_t v) { return p.active.empty() || p.active[v]; }

struct Flipper {
  TetMesh& m;
  const TetFlipParams& p;

  double quality(const Tet& t) const { return quality_of(m, p, t); }
  /// The quality of a tet a flip would make, -infinity outside [min_floor, max_cap].
  double new_quality(const Tet& t) const {
    const auto [lo, hi] = dihedral_range(m, t);
    if (lo < p.min_floor || hi > p.max_cap) return -std::numeric_limits<double>::infinity();
    return std::min(lo / p.min_target, (180 - hi) / (180 - p.max_target));
  }
  double orient(const Tet& t) const {
    return mesh::orient(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]);
  }
  bool active(std::uint32_t v) const { return is_active(p, v); }
};

/// A flip found for a bad tet: the old tets and the new ones (positively oriented).
struct Flip {
  double quality = -std::numeric_limits<double>::infinity();
  std::vector<std::uint32_t> old;
  std::vector<Tet> made;
  bool face = false;  ///< a 2-3 flip (else an edge removal)
  /// A boundary edge removal: the two boundary triangles (indices) and what replaces them.
  std::array<std::uint32_t, 2> old_boundary{kNone, kNone};
  std::array<std::array<std::uint32_t, 3>, 2> new_boundary{};
  bool bent = false;  ///< the two boundary triangles were not coplanar (boundary_bend)
};

struct Tables {
  std::vector<double> q;          ///< #C quality (active tets only)
  std::vector<std::uint32_t> nb;  ///< 4 #C: the tet across face k (opposite vertex k)
  std::vector<std::array<std::uint32_t, 3>> edges;  ///< (a, b, tet), a < b, sorted
  /// Boundary triangles with an active vertex: (sorted vertices, index in m.boundary), sorted.
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> boundary;
};

/// The qualities of the active tets, and the adjacency tables of the tets that share a vertex
/// with a bad one (which is all a flip of a bad tet looks at: its faces' neighbours and its
/// edges' rings).
Tables build_tables(const Flipper& f, const std::vector<char>& tet_active) {
  const auto& cells = f.m.cells;
  Tables t;
  t.q.assign(cells.size(), 0);
  t.nb.assign(4 * cells.size(), kNone);
  std::vector<char> near(f.m.vertices.size(), 0);
  for (std::uint32_t c = 0; c < cells.size(); ++c) {
    if (!tet_active[c]) continue;
    t.q[c] = f.quality(cells[c]);
    if (t.q[c] < 1)
      for (auto v : cells[c]) near[v] = 1;
  }
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> faces;  // key, 4 tet + k
  for (std::uint32_t c = 0; c < cells.size(); ++c) {
    const Tet& x = cells[c];
    if (!tet_active[c] || !(near[x[0]] || near[x[1]] || near[x[2]] || near[x[3]])) continue;
    for (int k = 0; k < 4; ++k) {
      std::array<std::uint32_t, 3> key{x[(k + 1) % 4], x[(k + 2) % 4], x[(k + 3) % 4]};
      if (!f.active(key[0]) && !f.active(key[1]) && !f.active(key[2])) continue;
      std::sort(key.begin(), key.end());
      faces.push_back({key, 4 * c + static_cast<std::uint32_t>(k)});
    }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const std::uint32_t a = std::min(x[i], x[j]), b = std::max(x[i], x[j]);
        if (f.active(a) || f.active(b)) t.edges.push_back({a, b, c});
      }
  }
  std::sort(faces.begin(), faces.end());
  for (std::size_t i = 0; i + 1 < faces.size(); ++i)
    if (faces[i].first == faces[i + 1].first &&
        (i + 2 == faces.size() || faces[i + 2].first != faces[i].first)) {
      t.nb[faces[i].second] = faces[i + 1].second / 4;
      t.nb[faces[i + 1].second] = faces[i].second / 4;
      ++i;
    }
  std::sort(t.edges.begin(), t.edges.end());
  if (f.p.boundary_flips)
    for (std::uint32_t k = 0; k < f.m.boundary.size(); ++k) {
      std::array<std::uint32_t, 3> key = f.m.boundary[k];
      if (!f.active(key[0]) && !f.active(key[1]) && !f.active(key[2])) continue;
      std::sort(key.begin(), key.end());
      t.boundary.push_back({key, k});
    }
  std::sort(t.boundary.begin(), t.boundary.end());
  return t;
}

/// The best 2-3 flip across a face of tet c.
void try_23(const Flipper& f, const Tables& t, const std::vector<char>& busy, std::uint32_t c,
            Flip& best) {
  const Tet& x = f.m.cells[c];
  for (int k = 0; k < 4; ++k) {
    const std::uint32_t u = t.nb[4 * c + static_cast<std::uint32_t>(k)];
    if (u == kNone || busy[u] || f.m.cell_region[u] != f.m.cell_region[c]) continue;
    const std::uint32_t d = x[k];
    const std::array<std::uint32_t, 3> face{x[(k + 1) % 4], x[(k + 2) % 4], x[(k + 3) % 4]};
    std::uint32_t e = kNone;
    for (auto v : f.m.cells[u])
      if (v != face[0] && v != face[1] && v != face[2]) e = v;
    if (e == kNone) continue;
    std::array<Tet, 3> made;
    int s0 = 0;
    bool ok = true;
    double qn = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3 && ok; ++i) {
      made[i] = {face[i], face[(i + 1) % 3], d, e};
      const int s = sign(f.orient(made[i]));
      if (i == 0) s0 = s;
      ok = s != 0 && s == s0;
      if (s < 0) std::swap(made[i][0], made[i][1]);
      if (ok) qn = std::min(qn, f.new_quality(made[i]));
    }
    if (!ok || qn <= std::min(t.q[c], t.q[u]) + 1e-9 || qn <= best.quality) continue;
    best = {qn, {c, u}, {made.begin(), made.end()}, true};
  }
}

constexpr int kMaxRing = 7;

/// Per tet around edge ab, its two other vertices (the link edges); empty if a tet lacks ab.
std::vector<std::array<std::uint32_t, 2>> edge_links(const TetMesh& m, std::uint32_t a,
                                                     std::uint32_t b,
                                                     const std::vector<std::uint32_t>& tets) {
  std::vector<std::array<std::uint32_t, 2>> links;
  for (auto r : tets) {
    std::array<std::uint32_t, 2> l{kNone, kNone};
    int n = 0;
    for (auto v : m.cells[r])
      if (v != a && v != b && n < 2) l[n++] = v;
    if (n != 2) return {};
    links.push_back(l);
  }
  return links;
}

/// The ring of edge ab in cyclic order from the tets around it (sorted range [lo, hi) of the
/// edge table); empty unless the ring is closed (every other vertex in exactly two tets).
std::vector<std::uint32_t> edge_ring(const TetMesh& m, std::uint32_t a, std::uint32_t b,
                                     const std::vector<std::uint32_t>& tets) {
  const auto links = edge_links(m, a, b, tets);
  if (links.empty()) return {};
  std::vector<std::uint32_t> ring{links[0][0], links[0][1]};
  std::vector<char> used(links.size(), 0);
  used[0] = 1;
  while (ring.size() < links.size()) {
    bool found = false;
    for (std::size_t k = 0; k < links.size() && !found; ++k) {
      if (used[k]) continue;
      for (int e = 0; e < 2 && !found; ++e)
        if (links[k][e] == ring.back()) {
          ring.push_back(links[k][1 - e]);
          used[k] = 1;
          found = true;
        }
    }
    if (!found) return {};
  }
  // Closed: the last link joins the end back to the start.
  for (std::size_t k = 0; k < links.size(); ++k)
    if (!used[k]) {
      const auto& l = links[k];
      if (!((l[0] == ring.back() && l[1] == ring[0]) || (l[1] == ring.back() && l[0] == ring[0])))
        return {};
      used[k] = 1;
    }
  std::vector<std::uint32_t> sorted = ring;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return {};
  return ring;
}

/// Edge removal (Shewchuk's): the k tets around edge ab become 2 (k - 2), the best
/// triangulation of the ring polygon (dynamic programming over its diagonals) coned to a and to
/// b; sigma is the orientation sign a must have over every ring triangle (b the opposite). For
/// a boundary edge the ring is the open chain p0 .. pk of its k tets, and the polygon's closing
/// edge p0 pk becomes the new boundary edge (k + 1 polygon vertices, 2 (k - 1) tets).
void remove_edge(const Flipper& f, std::uint32_t a, std::uint32_t b,
                 const std::vector<std::uint32_t>& ring, int sigma, double old_q,
                 const std::vector<std::uint32_t>& tets, Flip& best) {
  const int k = static_cast<int>(ring.size());  // polygon vertices
  constexpr double kBad = -std::numeric_limits<double>::infinity();
  double q[kMaxRing + 1][kMaxRing + 1];
  int split[kMaxRing + 1][kMaxRing + 1];
  auto triangle_q = [&](int i, int mid, int j) {
    const Tet ta{ring[i], ring[mid], ring[j], a}, tb{ring[i], ring[mid], ring[j], b};
    if (sign(f.orient(ta)) != sigma || sign(f.orient(tb)) != -sigma) return kBad;
    return std::min(f.new_quality(ta), f.new_quality(tb));
  };
  for (int len = 1; len < k; ++len)
    for (int i = 0; i + len < k; ++i) {
      const int j = i + len;
      q[i][j] = len == 1 ? std::numeric_limits<double>::infinity() : kBad;
      split[i][j] = -1;
      for (int mid = i + 1; mid < j; ++mid) {
        const double v = std::min({q[i][mid], q[mid][j], triangle_q(i, mid, j)});
        if (v > q[i][j]) q[i][j] = v, split[i][j] = mid;
      }
    }
  const double qn = q[0][k - 1];
  if (qn <= old_q + 1e-9 || qn <= best.quality) return;
  Flip fl{qn, tets, {}, false};
  std::vector<std::array<int, 2>> todo{{0, k - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int mid = split[i][j];
    for (auto apex : {a, b}) {
      Tet t{ring[i], ring[mid], ring[j], apex};
      if (f.orient(t) < 0) std::swap(t[0], t[1]);
      fl.made.push_back(t);
    }
    todo.push_back({i, mid});
    todo.push_back({mid, j});
  }
  best = std::move(fl);
}

/// The open chain of boundary edge ab from the tets around it: p0 .. pk with p0 and pk the
/// apexes of its two boundary triangles; empty when the tets do not form one chain.
std::vector<std::uint32_t> edge_chain(const TetMesh& m, std::uint32_t a, std::uint32_t b,
                                      const std::vector<std::uint32_t>& tets) {
  const auto links = edge_links(m, a, b, tets);
  if (links.empty()) return {};
  std::vector<std::uint32_t> ends;
  for (const auto& l : links) ends.insert(ends.end(), l.begin(), l.end());
  std::sort(ends.begin(), ends.end());
  std::uint32_t start = kNone;
  int once = 0;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const bool single =
        (i == 0 || ends[i - 1] != ends[i]) && (i + 1 == ends.size() || ends[i + 1] != ends[i]);
    if (single && once++ == 0) start = ends[i];
  }
  if (once != 2) return {};
  std::vector<std::uint32_t> chain{start};
  std::vector<char> used(links.size(), 0);
  while (chain.size() <= links.size()) {
    bool found = false;
    for (std::size_t k = 0; k < links.size() && !found; ++k)
      for (int e = 0; e < 2 && !found && !used[k]; ++e)
        if (links[k][e] == chain.back()) {
          chain.push_back(links[k][1 - e]);
          used[k] = 1;
          found = true;
        }
    if (!found) return {};
  }
  return chain;
}

/// Boundary edge removal for edge ab of a bad tet: its two boundary triangles (a, b, p0) and
/// (a, b, pk) coplanar, of one marker, and ab not between two pinned vertices (a feature curve
/// edge stays); the new boundary triangles (p0, pk, a) and (p0, pk, b) keep the marker.
void try_boundary_edge(const Flipper& f, const Tables& t, std::uint32_t a, std::uint32_t b,
                       const std::vector<std::uint32_t>& tets, double old_q, Flip& best) {
  if (!f.p.boundary_flips || tets.empty() || tets.size() + 1 > kMaxRing) return;
  if (!f.p.pinned.empty() && f.p.pinned[a] && f.p.pinned[b]) return;
  const auto chain = edge_chain(f.m, a, b, tets);
  if (chain.size() < 3) return;
  const std::uint32_t c = chain.front(), d = chain.back();
  std::array<std::uint32_t, 2> faces{kNone, kNone};
  for (int e = 0; e < 2; ++e) {
    std::array<std::uint32_t, 3> key{a, b, e == 0 ? c : d};
    std::sort(key.begin(), key.end());
    const auto it =
        std::lower_bound(t.boundary.begin(), t.boundary.end(),
                         std::pair<std::array<std::uint32_t, 3>, std::uint32_t>{key, 0});
    if (it == t.boundary.end() || it->first != key) return;
    faces[e] = it->second;
  }
  const auto& m = f.m;
  if (m.boundary_marker[faces[0]] != m.boundary_marker[faces[1]]) return;
  // Coplanar: the unit normals of (a, b, c) and (a, b, d) agree to round-off.
  auto normal = [&](std::uint32_t x) {
    const auto &pa = m.vertices[a], &pb = m.vertices[b], &px = m.vertices[x];
    const Vec<3> u{pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const Vec<3> v{px[0] - pa[0], px[1] - pa[1], px[2] - pa[2]};
    Vec<3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (auto& x : n) x /= l;
    return n;
  };
  const Vec<3> nc = normal(c), nd = normal(d);
  // (a, b, c) and (a, b, d) as seen from the same side: their normals are opposite.
  const double tol = std::max(1e-12, 1 - std::cos(f.p.boundary_bend * std::numbers::pi / 180));
  const double turn = 1 + (nc[0] * nd[0] + nc[1] * nd[1] + nc[2] * nd[2]);
  if (!(turn <= tol)) return;
  for (int sigma : {1, -1}) {
    Flip fl;
    fl.quality = best.quality;
    remove_edge(f, a, b, chain, sigma, old_q, tets, fl);
    if (fl.made.empty()) continue;
    fl.old_boundary = faces;
    fl.bent = turn > 1e-12;
    // Outward: the face of its new tet with the fourth vertex on its negative side.
    for (int e = 0; e < 2; ++e) {
      const std::uint32_t apex = e == 0 ? a : b;
      for (const Tet& x : fl.made) {
        int hits = 0;
        std::uint32_t other = kNone;
        for (auto v : x) {
          if (v == c || v == d || v == apex)
            ++hits;
          else
            other = v;
        }
        if (hits != 3) continue;
        Tet tri{c, d, apex, other};
        if (f.orient(tri) > 0) std::swap(tri[0], tri[1]);
        fl.new_boundary[e] = {tri[0], tri[1], tri[2]};
      }
    }
    best = std::move(fl);
  }
}

/// The best edge removal (3-2 flip for a ring of three, 4-4, 5-6, ...) for an edge of tet c.
void try_edges(const Flipper& f, const Tables& t, const std::vector<char>& busy, std::uint32_t c,
               Flip& best) {
  const Tet& x = f.m.cells[c];
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const std::uint32_t a = std::min(x[i], x[j]), b = std::max(x[i], x[j]);
      if (!f.active(a) && !f.active(b)) continue;
      auto it =
          std::lower_bound(t.edges.begin(), t.edges.end(), std::array<std::uint32_t, 3>{a, b, 0});
      std::vector<std::uint32_t> tets;
      bool ok = true;
      double old_q = std::numeric_limits<double>::infinity();
      for (; it != t.edges.end() && (*it)[0] == a && (*it)[1] == b; ++it) {
        const std::uint32_t r = (*it)[2];
        ok = ok && !busy[r] && f.m.cell_region[r] == f.m.cell_region[c];
        old_q = std::min(old_q, t.q[r]);
        tets.push_back(r);
      }
      if (!ok || tets.size() > kMaxRing) continue;
      if (tets.size() >= 3) {
        const auto ring = edge_ring(f.m, a, b, tets);
        if (!ring.empty()) {
          for (int sigma : {1, -1}) remove_edge(f, a, b, ring, sigma, old_q, tets, best);
          continue;
        }
      }
      try_boundary_edge(f, t, a, b, tets, old_q, best);
    }
}

/// One pass; returns the number of flips. With `focus` (the vertices of the tets the previous
/// pass made) only the bad tets with a focus vertex are visited, and the tables cover the tets
/// around them: a bad tet away from every change has the neighbourhood it had when a pass last
/// found no flip for it with no neighbour busy, so it would find none again (every tet a flip
/// kills has its vertices among the made tets'). The flips are the same as a full pass's.
std::size_t flip_pass(const Flipper& f, TetFlipStats& st, std::vector<char>& touched_vertex,
                      bool first, const std::vector<char>* focus, std::vector<char>* made_vertex) {
  TetMesh& m = f.m;
  const auto n = static_cast<std::uint32_t>(m.cells.size());
  std::vector<char> tet_active(n, 1);
  if (!f.p.active.empty())
    for (std::uint32_t c = 0; c < n; ++c) {
      const Tet& x = m.cells[c];
      tet_active[c] = f.active(x[0]) || f.active(x[1]) || f.active(x[2]) || f.active(x[3]);
    }
  std::vector<char> candidate;  // with focus: active tets with a focus vertex
  if (focus) {
    const auto has = [](const std::vector<char>& flag, const Tet& x) {
      return flag[x[0]] || flag[x[1]] || flag[x[2]] || flag[x[3]];
    };
    candidate.assign(n, 0);
    std::vector<char> around(m.vertices.size(), 0);  // the candidates' vertices
    for (std::uint32_t c = 0; c < n; ++c)
      if (tet_active[c] && has(*focus, m.cells[c])) {
        candidate[c] = 1;
        for (auto v : m.cells[c]) around[v] = 1;
      }
    for (std::uint32_t c = 0; c < n; ++c) tet_active[c] = tet_active[c] && has(around, m.cells[c]);
  }
  const Tables t = build_tables(f, tet_active);
  std::vector<std::pair<double, std::uint32_t>> bad;
  for (std::uint32_t c = 0; c < n; ++c)
    if (tet_active[c] && t.q[c] < 1 && (!focus || candidate[c])) bad.push_back({t.q[c], c});
  std::sort(bad.begin(), bad.end());
  if (first) st.bad_before = bad.size();
  st.bad_after = bad.size();
  std::vector<char> busy(n, 0);  // dead or changed in this pass
  std::vector<Tet> made;
  std::vector<int> made_region;
  std::size_t flips = 0;
  for (const auto& [q, c] : bad) {
    if (busy[c]) continue;
    Flip best;
    try_23(f, t, busy, c, best);
    try_edges(f, t, busy, c, best);
    if (best.made.empty()) continue;
    const int region = m.cell_region[c];
    for (auto o : best.old) busy[o] = 1;
    if (best.old_boundary[0] != kNone) {
      for (int e = 0; e < 2; ++e) m.boundary[best.old_boundary[e]] = best.new_boundary[e];
      ++st.boundary_edge_removals;
      if (best.bent) ++st.bent_boundary_edge_removals;
    }
    for (const Tet& x : best.made) {
      made.push_back(x);
      made_region.push_back(region);
      for (auto v : x) touched_vertex[v] = 1, (*made_vertex)[v] = 1;
    }
    ++(best.face ? st.flips23 : st.edge_removals);
    ++flips;
  }
  if (flips == 0) return 0;
  std::size_t w = 0;
  for (std::uint32_t c = 0; c < n; ++c)
    if (!busy[c]) m.cells[w] = m.cells[c], m.cell_region[w] = m.cell_region[c], ++w;
  m.cells.resize(w);
  m.cell_region.resize(w);
  m.cells.insert(m.cells.end(), made.begin(), made.end());
  m.cell_region.insert(m.cell_region.end(), made_region.begin(), made_region.end());
  return flips;
}

}  // namespace

std::size_t count_bad_tets(const TetMesh& m, const TetFlipParams& params) {
  std::size_t bad = 0;
  for (const Tet& x : m.cells) {
    const bool active = is_active(params, x[0]) || is_active(params, x[1]) ||
                        is_active(params, x[2]) || is_active(params, x[3]);
    if (active && quality_of(m, params, x) < 1) ++bad;
  }
  return bad;
}

void flip_tets(TetMesh& m, const TetFlipParams& params, TetFlipStats* stats) {
  if (!(params.min_target > 0 && params.min_target < 60 && params.max_target > 60 &&
        params.max_target < 180))
    throw ParameterError("flip targets must satisfy 0 < min < 60 < max < 180 degrees");
  if (params.passes < 0) throw ParameterError("flip passes must be >= 0");
  if (!(params.boundary_bend >= 0 && params.boundary_bend < 90))
    throw ParameterError("flip boundary_bend must be in [0, 90) degrees");
  if (!params.active.empty() && params.active.size() != m.vertices.size())
    throw ParameterError("flip_tets: `active` must have one flag per vertex");
  if (!params.pinned.empty() && params.pinned.size() != m.vertices.size())
    throw ParameterError("flip_tets: `pinned` must have one flag per vertex");
  const auto t0 = std::chrono::steady_clock::now();
  TetFlipStats st;
  const Flipper f{m, params};
  std::vector<char> touched(m.vertices.size(), 0);
  std::vector<char> focus, made(m.vertices.size(), 0);  // the last pass's made tets' vertices
  for (int pass = 0; pass < params.passes; ++pass) {
    ++st.passes;
    const bool all = pass == 0 || !params.focus_passes;
    if (flip_pass(f, st, touched, pass == 0, all ? nullptr : &focus, &made) == 0) break;
    focus.swap(made);
    made.assign(m.vertices.size(), 0);
  }
  st.bad_after = count_bad_tets(m, params);
  for (std::uint32_t v = 0; v < touched.size(); ++v)
    if (touched[v]) st.touched.push_back(v);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
}

}  // namespace treemesh::mesh
