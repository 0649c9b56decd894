// Conformity validators (see conformity.h). Facets are matched by sorting (sorted vertex triple or
// pair, then the cell), which keeps the reported violation deterministic; the orientation of a
// facet relative to its sorted key is one parity bit, and two cells use a shared facet in
// opposite orientations exactly when their bits differ. Hanging vertices are found by
// intersecting vertex boxes with edge / face bounding boxes (CGAL's box_intersection_d); all
// geometric decisions are CGAL's exact predicates. Deliberately independent of the meshers.
#include "treemesh/check/conformity.h"

#include <CGAL/box_intersection_d.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "treemesh/core/format.h"

namespace treemesh::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

Validation fail(std::string m) { return {false, std::move(m)}; }

template <int Dim>
auto point(const Vec<Dim>& p) {
  if constexpr (Dim == 2)
    return K::Point_2(p[0], p[1]);
  else
    return K::Point_3(p[0], p[1], p[2]);
}

template <int Dim>
constexpr const char* cell_name() {
  return Dim == 2 ? "triangle" : "tetrahedron";
}
template <int Dim>
constexpr const char* cells_name() {
  return Dim == 2 ? "triangles" : "tetrahedra";
}
template <int Dim>
constexpr const char* facet_name() {
  return Dim == 2 ? "edge" : "face";
}

/// Local facets of a cell, oriented as the cell's boundary (outward / domain on the left), each
/// opposite the vertex of its number (conformity.h).
template <int Dim>
constexpr std::array<std::array<int, Dim>, Dim + 1> local_facets() {
  if constexpr (Dim == 2)
    return {{{1, 2}, {2, 0}, {0, 1}}};
  else
    return {{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};
}

/// Sorts `f` in place; returns the parity of the sorting permutation (true = odd).
template <std::size_t N>
bool sort_with_parity(std::array<std::uint32_t, N>& f) {
  bool odd = false;
  for (std::size_t i = 1; i < N; ++i)
    for (std::size_t j = i; j > 0 && f[j - 1] > f[j]; --j) {
      std::swap(f[j - 1], f[j]);
      odd = !odd;
    }
  return odd;
}

template <int Dim>
struct Describe {
  const SimplexMesh<Dim>& m;

  std::string vertex(std::uint32_t v) const {
    return "vertex " + std::to_string(v) + " " + to_string<Dim>(m.vertices[v]);
  }
  /// "triangle 3 (4, 5, 6)" and, when `coords`, the corners' coordinates.
  std::string cell(std::size_t c, bool coords = true) const {
    std::ostringstream s;
    s << cell_name<Dim>() << ' ' << c << " (";
    for (int i = 0; i <= Dim; ++i) s << (i ? ", " : "") << m.cells[c][i];
    s << ')';
    if (coords) {
      s << " at";
      for (int i = 0; i <= Dim; ++i) {
        const auto v = m.cells[c][i];
        s << (i ? ", " : " ") << (v < m.vertices.size() ? to_string<Dim>(m.vertices[v]) : "?");
      }
    }
    return s.str();
  }
  template <std::size_t N>
  std::string simplex(const std::array<std::uint32_t, N>& f) const {
    std::ostringstream s;
    s << '(';
    for (std::size_t i = 0; i < N; ++i) s << (i ? ", " : "") << f[i];
    s << ") at";
    for (std::size_t i = 0; i < N; ++i) s << (i ? " - " : " ") << to_string<Dim>(m.vertices[f[i]]);
    return s.str();
  }
};

/// One cell's facet: sorted vertex key, the cell, the local facet number and the parity of the
/// cell's orientation of it relative to the key.
template <int Dim>
struct FacetRec {
  std::array<std::uint32_t, Dim> key;
  std::uint32_t cell;
  std::uint8_t local;
  bool odd;
  bool operator<(const FacetRec& o) const {
    for (int i = 0; i < Dim; ++i)
      if (key[i] != o.key[i]) return key[i] < o.key[i];
    return cell < o.cell;
  }
};

/// A necessary condition for p to lie in the relative interior of the simplex f, exact and free
/// of arithmetic: a combination with positive weights is strictly between the corners' extreme
/// coordinates on every axis where they differ, and equal to them where they agree. It spares
/// the predicates the many lattice vertices on the boundary of a simplex's bounding box.
template <int Dim, std::size_t N>
bool in_open_span_box(const SimplexMesh<Dim>& m, const std::array<std::uint32_t, N>& f,
                      const Vec<Dim>& p) {
  for (int a = 0; a < Dim; ++a) {
    double lo = m.vertices[f[0]][a], hi = lo;
    for (std::size_t i = 1; i < N; ++i) {
      lo = std::min(lo, m.vertices[f[i]][a]);
      hi = std::max(hi, m.vertices[f[i]][a]);
    }
    if (lo == hi ? p[a] != lo : !(lo < p[a] && p[a] < hi)) return false;
  }
  return true;
}

/// Candidate (vertex, simplex) pairs whose closed bounding boxes meet, from CGAL's
/// box_intersection_d (streamed segment tree: O(n log^d n + k), whatever the size distribution,
/// so graded meshes cost no more than uniform ones). Calls f(vertex, simplex index).
template <int Dim, std::size_t N, class F>
void near_pairs(const SimplexMesh<Dim>& m, const std::vector<char>& used,
                const std::vector<std::array<std::uint32_t, N>>& simplices, F&& f) {
  // Half-open boxes [lo, hi) that meet exactly when p is strictly inside the simplex's box on
  // every axis where the simplex has extent and equal to it elsewhere (the necessary condition
  // of in_open_span_box): point [p, p+), simplex [lo+, hi) or [lo, lo+) on a flat axis, where
  // x+ is the next double up. The many vertices on a box's boundary are never reported.
  using IBox = CGAL::Box_intersection_d::Box_with_info_d<double, Dim, std::uint32_t>;
  auto next = [](double x) { return std::nextafter(x, INFINITY); };
  std::vector<IBox> points, boxes;
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
    if (!used[v]) continue;
    double lo[Dim], hi[Dim];
    for (int a = 0; a < Dim; ++a) lo[a] = m.vertices[v][a], hi[a] = next(lo[a]);
    points.emplace_back(lo, hi, v);
  }
  for (std::uint32_t k = 0; k < simplices.size(); ++k) {
    double lo[Dim], hi[Dim];
    for (int a = 0; a < Dim; ++a) lo[a] = hi[a] = m.vertices[simplices[k][0]][a];
    for (std::size_t i = 1; i < N; ++i)
      for (int a = 0; a < Dim; ++a) {
        lo[a] = std::min(lo[a], m.vertices[simplices[k][i]][a]);
        hi[a] = std::max(hi[a], m.vertices[simplices[k][i]][a]);
      }
    for (int a = 0; a < Dim; ++a) {
      if (lo[a] == hi[a]) hi[a] = next(hi[a]);
      else lo[a] = next(lo[a]);
    }
    boxes.emplace_back(lo, hi, k);
  }
  // Cutoff 1000 (default 10): measured about 1.5x faster on graded stuffing meshes.
  CGAL::box_intersection_d(
      points.begin(), points.end(), boxes.begin(), boxes.end(),
      [&](const IBox& p, const IBox& b) { f(p.info(), b.info()); }, std::ptrdiff_t{1000},
      CGAL::Box_intersection_d::HALF_OPEN);
}


template <int Dim, std::size_t N>
void bbox(const SimplexMesh<Dim>& m, const std::array<std::uint32_t, N>& f,
          std::type_identity_t<Vec<Dim>>& lo, std::type_identity_t<Vec<Dim>>& hi) {
  lo = hi = m.vertices[f[0]];
  for (std::size_t i = 1; i < N; ++i)
    for (int a = 0; a < Dim; ++a) {
      lo[a] = std::min(lo[a], m.vertices[f[i]][a]);
      hi[a] = std::max(hi[a], m.vertices[f[i]][a]);
    }
}

/// True when p lies strictly between a and b on their line (exact).
template <int Dim>
bool inside_edge(const Vec<Dim>& a, const Vec<Dim>& b, const Vec<Dim>& p) {
  const auto pa = point<Dim>(a), pb = point<Dim>(b), pp = point<Dim>(p);
  return CGAL::collinear(pa, pp, pb) && CGAL::collinear_are_strictly_ordered_along_line(pa, pp, pb);
}

/// True when p lies in the relative interior of the (non-degenerate) triangle abc (exact).
bool inside_face(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& p) {
  const auto pa = point<3>(a), pb = point<3>(b), pc = point<3>(c), pp = point<3>(p);
  if (CGAL::orientation(pa, pb, pc, pp) != CGAL::COPLANAR) return false;
  return CGAL::coplanar_orientation(pa, pb, pc, pp) == CGAL::POSITIVE &&
         CGAL::coplanar_orientation(pb, pc, pa, pp) == CGAL::POSITIVE &&
         CGAL::coplanar_orientation(pc, pa, pb, pp) == CGAL::POSITIVE;
}

template <int Dim>
struct CoordHash {
  std::size_t operator()(const Vec<Dim>& p) const {
    std::size_t h = 0;
    for (double x : p) h = h * 0x9E3779B97F4A7C15ull + std::hash<double>()(x + 0.0);  // -0 == +0
    return h;
  }
};

/// The cells' facets sorted by key and grouped by equal keys: the table checks 5, 7, 8, 10 and
/// 11 read.
template <int Dim>
struct FacetTable {
  using Facet = std::array<std::uint32_t, Dim>;
  static constexpr auto kLocal = local_facets<Dim>();

  const SimplexMesh<Dim>& m;
  std::vector<FacetRec<Dim>> facets;
  std::vector<std::size_t> group_start;  // start of each group of equal keys, plus the end

  explicit FacetTable(const SimplexMesh<Dim>& mesh) : m(mesh) {
    const std::size_t nc = m.cells.size();
    facets.reserve((Dim + 1) * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int f = 0; f <= Dim; ++f) {
        FacetRec<Dim> r;
        for (int i = 0; i < Dim; ++i) r.key[i] = m.cells[c][kLocal[f][i]];
        r.odd = sort_with_parity(r.key);
        r.cell = static_cast<std::uint32_t>(c);
        r.local = static_cast<std::uint8_t>(f);
        facets.push_back(r);
      }
    std::sort(facets.begin(), facets.end());
    for (std::size_t i = 0; i < facets.size(); ++i)
      if (i == 0 || facets[i].key != facets[i - 1].key) group_start.push_back(i);
    group_start.push_back(facets.size());
  }
  /// The facet as its cell orients it.
  Facet oriented(const FacetRec<Dim>& r) const {
    Facet f;
    for (int i = 0; i < Dim; ++i) f[i] = m.cells[r.cell][kLocal[r.local][i]];
    return f;
  }
  /// The group number of a sorted key, or npos.
  std::size_t find_group(const Facet& key) const {
    auto it = std::lower_bound(group_start.begin(), group_start.end() - 1, key,
                               [&](std::size_t s, const Facet& k) { return facets[s].key < k; });
    if (it == group_start.end() - 1 || facets[*it].key != key) return std::size_t(-1);
    return static_cast<std::size_t>(it - group_start.begin());
  }
};

/// Check 1: the per-cell and per-facet arrays have one entry each.
template <int Dim>
Validation check_sizes(const SimplexMesh<Dim>& m) {
  const std::size_t nc = m.cells.size();
  if (m.cell_region.size() != nc)
    return fail("cell_region has " + std::to_string(m.cell_region.size()) + " entries for " +
                std::to_string(nc) + " cells");
  if (m.boundary_marker.size() != m.boundary.size())
    return fail("boundary_marker has " + std::to_string(m.boundary_marker.size()) +
                " entries for " + std::to_string(m.boundary.size()) + " boundary facets");
  return {};
}

/// Check 2: every coordinate is finite.
template <int Dim>
Validation check_finite(const SimplexMesh<Dim>& m, const Describe<Dim>& d) {
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (!is_finite<Dim>(m.vertices[v]))
      return fail(d.vertex(static_cast<std::uint32_t>(v)) + " is not finite");
  return {};
}

/// Check 3: cells name existing, distinct vertices; marks the vertices used in `used`.
template <int Dim>
Validation check_indices(const SimplexMesh<Dim>& m, const Describe<Dim>& d,
                         std::vector<char>& used) {
  const std::size_t nv = m.vertices.size(), nc = m.cells.size();
  used.assign(nv, 0);
  for (std::size_t c = 0; c < nc; ++c)
    for (int i = 0; i <= Dim; ++i) {
      const auto v = m.cells[c][i];
      if (v >= nv)
        return fail(d.cell(c, false) + " refers to vertex " + std::to_string(v) +
                    ", but the mesh has " + std::to_string(nv) + " vertices");
      for (int j = 0; j < i; ++j)
        if (m.cells[c][j] == v) return fail(d.cell(c) + " uses vertex " + std::to_string(v) + " twice");
      used[v] = 1;
    }
  return {};
}

/// Check 4: every cell is non-degenerate and positively oriented.
template <int Dim>
Validation check_orientation(const SimplexMesh<Dim>& m, const Describe<Dim>& d) {
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto& t = m.cells[c];
    CGAL::Orientation o;
    if constexpr (Dim == 2)
      o = CGAL::orientation(point<2>(m.vertices[t[0]]), point<2>(m.vertices[t[1]]),
                            point<2>(m.vertices[t[2]]));
    else
      o = CGAL::orientation(point<3>(m.vertices[t[0]]), point<3>(m.vertices[t[1]]),
                            point<3>(m.vertices[t[2]]), point<3>(m.vertices[t[3]]));
    if (o == CGAL::ZERO)
      return fail(d.cell(c) + " is degenerate: zero " + (Dim == 2 ? "area" : "volume") +
                  (Dim == 2 ? " (collinear corners)" : " (coplanar corners)"));
    if (o == CGAL::NEGATIVE)
      return fail(d.cell(c) + " is negatively oriented (" +
                  (Dim == 2 ? "clockwise" : "det[b - a, c - a, d - a] < 0") + ")");
  }
  return {};
}

/// Check 5: a facet is shared by at most two cells, in opposite orientations.
template <int Dim>
Validation check_facet_sharing(const FacetTable<Dim>& ft, const Describe<Dim>& d) {
  const auto& facets = ft.facets;
  const auto& group_start = ft.group_start;
  const char* cnames = cells_name<Dim>();
  const char* fname = facet_name<Dim>();
  for (std::size_t g = 0; g + 1 < group_start.size(); ++g) {
    const std::size_t b = group_start[g], e = group_start[g + 1];
    if (e - b > 2) {
      std::string cells;
      for (std::size_t i = b; i < e; ++i)
        cells += (i > b ? ", " : "") + std::to_string(facets[i].cell);
      return fail(std::string(fname) + " " + d.simplex(facets[b].key) + " is shared by " +
                  std::to_string(e - b) + " " + cnames + " " + cells +
                  " (at most 2 allowed)");
    }
    if (e - b == 2 && facets[b].odd == facets[b + 1].odd)
      return fail(std::string(cnames) + " " + std::to_string(facets[b].cell) + " and " +
                  std::to_string(facets[b + 1].cell) + " share " + fname + " " +
                  d.simplex(ft.oriented(facets[b])) +
                  " with the same orientation (they overlap or are inconsistently oriented)");
  }
  return {};
}

/// Check 6: no two used vertices have the same coordinates.
template <int Dim>
Validation check_duplicate_vertices(const SimplexMesh<Dim>& m, const std::vector<char>& used) {
  const std::size_t nv = m.vertices.size();
  std::unordered_map<Vec<Dim>, std::uint32_t, CoordHash<Dim>> first;
  first.reserve(nv);
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    auto [it, fresh] = first.try_emplace(m.vertices[v], v);
    if (!fresh)
      return fail("vertices " + std::to_string(it->second) + " and " + std::to_string(v) +
                  " coincide at " + to_string<Dim>(m.vertices[v]) + " (a crack)");
  }
  return {};
}

/// The mesh's unique edges, sorted, each with a cell holding it (in 3D none yet: 0xffffffff,
/// looked up only for a message).
template <int Dim>
std::vector<std::pair<std::array<std::uint32_t, 2>, std::uint32_t>> unique_edges(
    const FacetTable<Dim>& ft) {
  const auto& m = ft.m;
  const std::size_t nc = m.cells.size();
  std::vector<std::pair<std::array<std::uint32_t, 2>, std::uint32_t>> edges;
  if constexpr (Dim == 2) {
    for (std::size_t g = 0; g + 1 < ft.group_start.size(); ++g)
      edges.push_back({ft.facets[ft.group_start[g]].key, ft.facets[ft.group_start[g]].cell});
  } else {
    // Sorted unique edges as 64-bit keys; the cell named in a message (the smallest holding
    // the edge) is looked up only when one is needed.
    std::vector<std::uint64_t> keys;
    keys.reserve(6 * nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          const std::uint32_t a = m.cells[c][i], b = m.cells[c][j];
          keys.push_back(a < b ? std::uint64_t(a) << 32 | b : std::uint64_t(b) << 32 | a);
        }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    edges.reserve(keys.size());
    for (auto k : keys) edges.push_back({{std::uint32_t(k >> 32), std::uint32_t(k)}, 0xffffffffu});
  }
  return edges;
}

/// Check 7, edges: no used vertex lies inside an edge. The reported one is the violation of the
/// smallest edge in sorted order, so the message does not depend on the order
/// box_intersection_d reports pairs in.
template <int Dim>
Validation check_hanging_edges(const FacetTable<Dim>& ft, const Describe<Dim>& d,
                               const std::vector<char>& used) {
  const auto& m = ft.m;
  const std::size_t nc = m.cells.size();
  auto edges = unique_edges(ft);
  std::vector<std::array<std::uint32_t, 2>> edge_keys;
  edge_keys.reserve(edges.size());
  for (const auto& e : edges) edge_keys.push_back(e.first);
  constexpr std::uint32_t kNone = 0xffffffffu;
  std::uint32_t bad_edge = kNone, bad_vertex = 0;
  near_pairs(m, used, edge_keys, [&](std::uint32_t v, std::uint32_t k) {
    const auto& e = edge_keys[k];
    if (v == e[0] || v == e[1] || k > bad_edge) return;
    if (!in_open_span_box<Dim>(m, e, m.vertices[v])) return;
    if (!inside_edge<Dim>(m.vertices[e[0]], m.vertices[e[1]], m.vertices[v])) return;
    if (k < bad_edge || v < bad_vertex) bad_edge = k, bad_vertex = v;
  });
  if (bad_edge != kNone) {
    auto& [e, cell] = edges[bad_edge];
    for (std::uint32_t c = 0; c < nc && cell == 0xffffffffu; ++c)
      if (std::find(m.cells[c].begin(), m.cells[c].end(), e[0]) != m.cells[c].end() &&
          std::find(m.cells[c].begin(), m.cells[c].end(), e[1]) != m.cells[c].end())
        cell = c;
    return fail(d.vertex(bad_vertex) + " lies inside edge " + d.simplex(e) + " of " +
                d.cell(cell, false) + " (a hanging node / T-junction)");
  }
  return {};
}

/// Check 7, faces (3D): no used vertex lies inside a face; the smallest face's violation, as for
/// edges.
Validation check_hanging_faces(const FacetTable<3>& ft, const Describe<3>& d,
                               const std::vector<char>& used) {
  const auto& m = ft.m;
  constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::uint32_t> face_cell;
  for (std::size_t g = 0; g + 1 < ft.group_start.size(); ++g) {
    faces.push_back(ft.facets[ft.group_start[g]].key);
    face_cell.push_back(ft.facets[ft.group_start[g]].cell);
  }
  std::uint32_t bad_face = kNone, bad_vertex = 0;
  near_pairs(m, used, faces, [&](std::uint32_t v, std::uint32_t k) {
    const auto& f = faces[k];
    if (v == f[0] || v == f[1] || v == f[2] || k > bad_face) return;
    if (!in_open_span_box<3>(m, f, m.vertices[v])) return;
    if (!inside_face(m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]], m.vertices[v])) return;
    if (k < bad_face || v < bad_vertex) bad_face = k, bad_vertex = v;
  });
  if (bad_face != kNone)
    return fail(d.vertex(bad_vertex) + " lies inside face " + d.simplex(faces[bad_face]) + " of " +
                d.cell(face_cell[bad_face], false) + " (a hanging node)");
  return {};
}

/// Check 8 (3D): the boundary faces form a closed, consistently oriented surface.
Validation check_boundary_surface(const FacetTable<3>& ft, const Describe<3>& d) {
  struct Ridge {
    std::array<std::uint32_t, 2> key;
    bool odd;
    std::uint32_t cell;
    bool operator<(const Ridge& o) const {
      return key != o.key ? key < o.key : odd != o.odd ? odd < o.odd : cell < o.cell;
    }
  };
  const auto& group_start = ft.group_start;
  std::vector<Ridge> ridges;
  for (std::size_t g = 0; g + 1 < group_start.size(); ++g) {
    if (group_start[g + 1] - group_start[g] != 1) continue;
    const auto& r = ft.facets[group_start[g]];
    const FacetTable<3>::Facet f = ft.oriented(r);
    for (int i = 0; i < 3; ++i) {
      Ridge rd{{f[i], f[(i + 1) % 3]}, false, r.cell};
      rd.odd = sort_with_parity(rd.key);
      ridges.push_back(rd);
    }
  }
  std::sort(ridges.begin(), ridges.end());
  for (std::size_t b = 0; b < ridges.size();) {
    std::size_t e = b;
    while (e < ridges.size() && ridges[e].key == ridges[b].key) ++e;
    std::string faces;
    for (std::size_t i = b; i < e; ++i)
      faces += (i > b ? ", " : "") + std::to_string(ridges[i].cell);
    if (e - b != 2)
      return fail("the boundary surface is not closed and manifold: its edge " +
                  d.simplex(ridges[b].key) + " is used by " + std::to_string(e - b) +
                  " boundary faces (of tetrahedra " + faces + "), not 2");
    if (ridges[b].odd == ridges[b + 1].odd)
      return fail(
          "the boundary surface is inconsistently oriented: its edge " + d.simplex(ridges[b].key) +
          " is used twice in the same direction (boundary faces of tetrahedra " + faces + ")");
    b = e;
  }
  return {};
}

/// Check 9: every vertex is used by a cell.
template <int Dim>
Validation check_unreferenced(const Describe<Dim>& d, const std::vector<char>& used) {
  std::size_t count = 0;
  std::uint32_t first = 0;
  for (std::uint32_t v = used.size(); v-- > 0;)
    if (!used[v]) ++count, first = v;
  if (count > 0)
    return fail(std::to_string(count) + (count == 1 ? " vertex is" : " vertices are") +
                " used by no " + cell_name<Dim>() + ", the first " + d.vertex(first));
  return {};
}

/// Check 10: each listed boundary facet is a facet of the mesh, listed once, oriented as its
/// cell and (unless allowed) not interior; records in `listed_by` which entry lists each group.
template <int Dim>
Validation check_listed_boundary(const FacetTable<Dim>& ft, const Describe<Dim>& d,
                                 const ConformityParams& params,
                                 std::vector<std::uint32_t>& listed_by) {
  using Facet = typename FacetTable<Dim>::Facet;
  const auto& m = ft.m;
  const auto& facets = ft.facets;
  const std::size_t nv = m.vertices.size();
  const char* cname = cell_name<Dim>();
  const char* cnames = cells_name<Dim>();
  listed_by.assign(ft.group_start.size(), std::uint32_t(-1));
  for (std::size_t b = 0; b < m.boundary.size(); ++b) {
    const Facet& f = m.boundary[b];
    const std::string what = "boundary facet " + std::to_string(b);
    for (int i = 0; i < Dim; ++i) {
      if (f[i] >= nv)
        return fail(what + " refers to vertex " + std::to_string(f[i]) + ", but the mesh has " +
                    std::to_string(nv) + " vertices");
      for (int j = 0; j < i; ++j)
        if (f[j] == f[i]) return fail(what + " uses vertex " + std::to_string(f[i]) + " twice");
    }
    Facet key = f;
    const bool odd = sort_with_parity(key);
    const std::size_t g = ft.find_group(key);
    if (g == std::size_t(-1))
      return fail(what + " " + d.simplex(f) + " is not " + (Dim == 2 ? "an edge" : "a face") +
                  " of any " + cname);
    if (listed_by[g] != std::uint32_t(-1))
      return fail(what + " " + d.simplex(f) + " is listed again (first as boundary facet " +
                  std::to_string(listed_by[g]) + ")");
    listed_by[g] = static_cast<std::uint32_t>(b);
    const std::size_t first = ft.group_start[g], count = ft.group_start[g + 1] - first;
    if (count == 1 && facets[first].odd != odd)
      return fail(
          what + " " + d.simplex(f) + " is oriented against its " + cname + " " +
          std::to_string(facets[first].cell) + ", which uses it as " +
          d.simplex(ft.oriented(facets[first])) +
          (Dim == 2 ? " (the domain must lie to its left)" : " (the normal must point outward)"));
    if (count == 2 && !params.allow_interior_facets)
      return fail(what + " " + d.simplex(f) + " is interior: " + cnames + " " +
                  std::to_string(facets[first].cell) + " and " +
                  std::to_string(facets[first + 1].cell) + " share it");
  }
  return {};
}

/// Check 11: every boundary facet of the mesh is in the boundary list.
template <int Dim>
Validation check_complete_boundary(const FacetTable<Dim>& ft, const Describe<Dim>& d,
                                   const std::vector<std::uint32_t>& listed_by) {
  const auto& group_start = ft.group_start;
  for (std::size_t g = 0; g + 1 < group_start.size(); ++g)
    if (group_start[g + 1] - group_start[g] == 1 && listed_by[g] == std::uint32_t(-1)) {
      const auto& r = ft.facets[group_start[g]];
      return fail("boundary " + std::string(facet_name<Dim>()) + " " + d.simplex(ft.oriented(r)) +
                  " of " + d.cell(r.cell, false) + " is missing from the boundary list");
    }
  return {};
}

/// Checks 1-11 in order; the first violation found.
template <int Dim>
Validation check(const SimplexMesh<Dim>& m, const ConformityParams& params) {
  const Describe<Dim> d{m};
  std::vector<char> used;
  if (Validation v = check_sizes(m); !v) return v;
  if (Validation v = check_finite(m, d); !v) return v;
  if (Validation v = check_indices(m, d, used); !v) return v;
  if (Validation v = check_orientation(m, d); !v) return v;
  const FacetTable<Dim> ft(m);
  if (Validation v = check_facet_sharing(ft, d); !v) return v;
  if (Validation v = check_duplicate_vertices(m, used); !v) return v;
  if (!m.cells.empty()) {
    if (Validation v = check_hanging_edges(ft, d, used); !v) return v;
    if constexpr (Dim == 3)
      if (Validation v = check_hanging_faces(ft, d, used); !v) return v;
  }
  if constexpr (Dim == 3)
    if (Validation v = check_boundary_surface(ft, d); !v) return v;
  if (!params.allow_unreferenced_vertices)
    if (Validation v = check_unreferenced(d, used); !v) return v;
  std::vector<std::uint32_t> listed_by;
  if (Validation v = check_listed_boundary(ft, d, params, listed_by); !v) return v;
  if (!m.boundary.empty() && params.require_complete_boundary)
    if (Validation v = check_complete_boundary(ft, d, listed_by); !v) return v;
  return {};
}

}  // namespace

Validation is_conforming(const SimplexMesh<2>& m, const ConformityParams& params) {
  return check<2>(m, params);
}

Validation is_conforming(const SimplexMesh<3>& m, const ConformityParams& params) {
  return check<3>(m, params);
}

}  // namespace treemesh::mesh
