// Conformity validators (see conformity.h). Facets are matched by a counting sort on their
// smallest vertex and small sorts of the buckets, which puts them in the order of (sorted key,
// cell) and keeps the reported violation deterministic; the orientation of a facet relative to
// its sorted key is one parity bit, and two cells use a shared facet in opposite orientations
// exactly when their bits differ. In 3D the boundary surface, when it is one closed embedded
// surface, proves that no vertex hangs (conformity.h); otherwise, and in 2D, hanging vertices
// are found by intersecting vertex boxes with edge / face bounding boxes (CGAL's
// box_intersection_d). All geometric decisions are CGAL's exact predicates. Deliberately
// independent of the meshers.
#include "treemesh/check/conformity.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"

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
      if (lo[a] == hi[a])
        hi[a] = next(hi[a]);
      else
        lo[a] = next(lo[a]);
    }
    boxes.emplace_back(lo, hi, k);
  }
  // Cutoff 1000 (default 10): measured about 1.5x faster on graded stuffing meshes.
  CGAL::box_intersection_d(
      points.begin(), points.end(), boxes.begin(), boxes.end(),
      [&](const IBox& p, const IBox& b) { f(p.info(), b.info()); }, std::ptrdiff_t{1000},
      CGAL::Box_intersection_d::HALF_OPEN);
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

/// The cells' facets grouped by their sorted vertex key (a, b[, c]), in the order of (key,
/// cell) that a comparison sort would give, without one: a counting sort on the smallest vertex
/// a, then each bucket (the facets whose smallest vertex is a, about 4 #C / #V of them) sorted
/// by the other vertices and the cell. A record keeps the key's other vertices and the cell;
/// the local facet number and the orientation parity are derived from the cell when needed.
/// Linear in #C (plus the sorts of the small buckets); 4 (Dim + 1) bytes per facet and 8 per
/// vertex. The table checks 5, 7, 8, 10 and 11 read.
template <int Dim>
class FacetTable {
 public:
  using Facet = std::array<std::uint32_t, Dim>;
  static constexpr auto kLocal = local_facets<Dim>();
  /// The key without its smallest vertex, packed so that integer order is key order (2D: b,
  /// 3D: b << 32 | c), and the cell.
  struct Rec {
    std::array<std::uint32_t, Dim - 1> other;
    std::uint32_t code;  // cell << 1 | parity of the cell's orientation of the facet
    std::uint32_t cell() const { return code >> 1; }
    bool odd() const { return code & 1; }
    std::uint64_t rest() const {
      if constexpr (Dim == 2)
        return other[0];
      else
        return std::uint64_t(other[0]) << 32 | other[1];
    }
  };
  static constexpr std::size_t npos = std::size_t(-1);

  const SimplexMesh<Dim>& m;

  explicit FacetTable(const SimplexMesh<Dim>& mesh) : m(mesh) {
    // With the cell's vertices sorted (s, permutation parity p), the facet opposite s[i] has
    // the sorted key s without s[i], its smallest vertex s[0] (s[1] for i = 0), and the cell
    // orients it with parity p ^ (i odd): facet f is (-1)^f (the cell without vertex f).
    const std::size_t nc = m.cells.size();
    start_.assign(m.vertices.size() + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) {
      auto s = m.cells[c];
      sort_with_parity(s);
      start_[s[0] + 1] += Dim;
      ++start_[s[1] + 1];
    }
    for (std::size_t v = 1; v < start_.size(); ++v) start_[v] += start_[v - 1];
    size_ = (Dim + 1) * nc;
    recs_.reset(new Rec[size_]);  // not zeroed: every record is written below
    for (std::size_t c = 0; c < nc; ++c) {
      auto s = m.cells[c];
      const std::uint32_t p = sort_with_parity(s);
      const auto code = static_cast<std::uint32_t>(c) << 1;
      for (int i = 0; i <= Dim; ++i) {
        Rec r;
        for (int k = 0, j = 0; k <= Dim; ++k)
          if (k != i && j++ > 0) r.other[j - 2] = s[k];
        r.code = code | (p ^ std::uint32_t(i & 1));
        recs_[start_[s[i == 0 ? 1 : 0]]++] = r;  // start_[v] walks to the start of bucket v + 1
      }
    }
    for (std::size_t v = start_.size() - 1; v > 0; --v) start_[v] = start_[v - 1];
    start_[0] = 0;
    // The buckets are disjoint: sorted in parallel chunks of vertices (the same result).
    parallel::for_chunks(start_.size() - 1, 8192, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v) sort_bucket(start_[v], start_[v + 1]);
    });
  }

  std::size_t size() const { return size_; }
  const Rec& rec(std::size_t i) const { return recs_[i]; }
  static Facet key(std::uint32_t a, const Rec& r) {
    Facet k;
    k[0] = a;
    for (int i = 1; i < Dim; ++i) k[i] = r.other[i - 1];
    return k;
  }
  /// Local facet f of cell c as the cell orients it.
  Facet facet_of(std::uint32_t c, int f) const {
    Facet out;
    for (int i = 0; i < Dim; ++i) out[i] = m.cells[c][kLocal[f][i]];
    return out;
  }
  /// The local facet number of record r of key k: the cell's vertex not in k (facet i is
  /// opposite vertex i).
  int local(const Facet& k, const Rec& r) const {
    const auto& cell = m.cells[r.cell()];
    for (int i = 0; i < Dim; ++i)
      if (std::find(k.begin(), k.end(), cell[i]) == k.end()) return i;
    return Dim;
  }
  /// The facet of record r (key k) as its cell orients it.
  Facet oriented(const Facet& k, const Rec& r) const { return facet_of(r.cell(), local(k, r)); }

  /// Calls f(key, first record, count) for every group of equal keys in key order while it
  /// returns true.
  template <class F>
  void for_each_group(F&& f) const {
    for (std::size_t a = 0; a + 1 < start_.size(); ++a)
      for (std::size_t i = start_[a], e = start_[a + 1]; i < e;) {
        std::size_t j = i + 1;
        while (j < e && recs_[j].rest() == recs_[i].rest()) ++j;
        if (!f(key(static_cast<std::uint32_t>(a), recs_[i]), i, j - i)) return;
        i = j;
      }
  }
  /// The first record of a sorted key and the size of its group, or {npos, 0}.
  std::pair<std::size_t, std::size_t> find_group(const Facet& k) const {
    if (k[0] + 1 >= start_.size()) return {npos, 0};
    const std::uint64_t rest = pack(k);
    const Rec* b = recs_.get() + start_[k[0]];
    const Rec* e = recs_.get() + start_[k[0] + 1];
    auto it =
        std::lower_bound(b, e, rest, [](const Rec& r, std::uint64_t x) { return r.rest() < x; });
    auto last = it;
    while (last != e && last->rest() == rest) ++last;
    if (it == last) return {npos, 0};
    return {static_cast<std::size_t>(it - recs_.get()), static_cast<std::size_t>(last - it)};
  }

 private:
  static std::uint64_t pack(const Facet& key) {
    if constexpr (Dim == 2)
      return key[1];
    else
      return std::uint64_t(key[1]) << 32 | key[2];
  }
  void sort_bucket(std::size_t b, std::size_t e) {
    auto less = [](const Rec& x, const Rec& y) {
      return x.rest() != y.rest() ? x.rest() < y.rest() : x.code < y.code;
    };
    if (e - b > 32) {
      std::sort(recs_.get() + b, recs_.get() + e, less);
      return;
    }
    // Insertion sort on the key alone: the records came in cell order, and a stable sort keeps
    // it within equal keys.
    for (std::size_t i = b + 1; i < e; ++i) {
      const Rec x = recs_[i];
      const std::uint64_t k = x.rest();
      std::size_t j = i;
      for (; j > b && recs_[j - 1].rest() > k; --j) recs_[j] = recs_[j - 1];
      recs_[j] = x;
    }
  }

  std::vector<std::size_t> start_;  // bucket v (smallest vertex v): [start_[v], start_[v + 1])
  std::unique_ptr<Rec[]> recs_;
  std::size_t size_ = 0;
};

/// Check 1: the per-cell and per-facet arrays have one entry each.
template <int Dim>
Validation check_sizes(const SimplexMesh<Dim>& m) {
  const std::size_t nc = m.cells.size();
  if (m.cell_region.size() != nc)
    return fail("cell_region has " + std::to_string(m.cell_region.size()) + " entries for " +
                std::to_string(nc) + " cells");
  if (nc >= (std::size_t(1) << 31))
    return fail("the mesh has " + std::to_string(nc) +
                " cells, more than the 2^31 - 1 that "
                "is_conforming's facet table holds");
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
        if (m.cells[c][j] == v)
          return fail(d.cell(c) + " uses vertex " + std::to_string(v) + " twice");
      used[v] = 1;
    }
  return {};
}

/// Check 4: every cell is non-degenerate and positively oriented (in parallel chunks; the first
/// bad cell in cell order is reported).
template <int Dim>
Validation check_orientation(const SimplexMesh<Dim>& m, const Describe<Dim>& d) {
  auto orient = [&](std::size_t c) {
    const auto& t = m.cells[c];
    if constexpr (Dim == 2)
      return CGAL::orientation(point<2>(m.vertices[t[0]]), point<2>(m.vertices[t[1]]),
                               point<2>(m.vertices[t[2]]));
    else
      return CGAL::orientation(point<3>(m.vertices[t[0]]), point<3>(m.vertices[t[1]]),
                               point<3>(m.vertices[t[2]]), point<3>(m.vertices[t[3]]));
  };
  const std::size_t nc = m.cells.size();
  constexpr std::size_t kGrain = 16384;
  std::vector<std::size_t> first_bad(parallel::chunk_count(nc, kGrain), nc);
  parallel::for_chunks(nc, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c)
      if (orient(c) != CGAL::POSITIVE) {
        first_bad[begin / kGrain] = c;
        return;
      }
  });
  for (const std::size_t c : first_bad) {
    if (c == nc) continue;
    if (orient(c) == CGAL::ZERO)
      return fail(d.cell(c) + " is degenerate: zero " + (Dim == 2 ? "area" : "volume") +
                  (Dim == 2 ? " (collinear corners)" : " (coplanar corners)"));
    return fail(d.cell(c) + " is negatively oriented (" +
                (Dim == 2 ? "clockwise" : "det[b - a, c - a, d - a] < 0") + ")");
  }
  return {};
}

/// Check 5: a facet is shared by at most two cells, in opposite orientations.
template <int Dim>
Validation check_facet_sharing(const FacetTable<Dim>& ft, const Describe<Dim>& d) {
  const char* cnames = cells_name<Dim>();
  const char* fname = facet_name<Dim>();
  Validation out;
  ft.for_each_group([&](const auto& key, std::size_t b, std::size_t n) {
    if (n > 2) {
      std::string cells;
      for (std::size_t i = b; i < b + n; ++i)
        cells += (i > b ? ", " : "") + std::to_string(ft.rec(i).cell());
      out = fail(std::string(fname) + " " + d.simplex(key) + " is shared by " + std::to_string(n) +
                 " " + cnames + " " + cells + " (at most 2 allowed)");
      return false;
    }
    if (n == 2 && ft.rec(b).odd() == ft.rec(b + 1).odd()) {
      out = fail(std::string(cnames) + " " + std::to_string(ft.rec(b).cell()) + " and " +
                 std::to_string(ft.rec(b + 1).cell()) + " share " + fname + " " +
                 d.simplex(ft.oriented(key, ft.rec(b))) +
                 " with the same orientation (they overlap or are inconsistently oriented)");
      return false;
    }
    return true;
  });
  return out;
}

/// A hash of a point's coordinates (-0 and +0 alike).
template <int Dim>
std::uint64_t coord_hash(const Vec<Dim>& p) {
  std::uint64_t h = 0;
  for (double x : p) {
    std::uint64_t bits;
    const double y = x + 0.0;
    std::memcpy(&bits, &y, sizeof bits);
    h = (h ^ bits) * 0x9E3779B97F4A7C15ull;
    h ^= h >> 29;
  }
  return h;
}

/// Check 6: no two used vertices have the same coordinates (an open-addressing table of vertex
/// indices, 8 bytes a vertex; the first pair in vertex order is reported).
template <int Dim>
Validation check_duplicate_vertices(const SimplexMesh<Dim>& m, const std::vector<char>& used) {
  const std::size_t nv = m.vertices.size();
  std::size_t cap = 16;
  while (cap < 2 * nv) cap *= 2;
  constexpr std::uint32_t kEmpty = 0xffffffffu;
  std::vector<std::uint32_t> slot(cap, kEmpty);
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    for (std::size_t h = coord_hash<Dim>(m.vertices[v]) & (cap - 1);; h = (h + 1) & (cap - 1)) {
      if (slot[h] == kEmpty) {
        slot[h] = v;
        break;
      }
      if (m.vertices[slot[h]] == m.vertices[v])
        return fail("vertices " + std::to_string(slot[h]) + " and " + std::to_string(v) +
                    " coincide at " + to_string<Dim>(m.vertices[v]) + " (a crack)");
    }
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
    ft.for_each_group([&](const auto& key, std::size_t b, std::size_t) {
      edges.push_back({key, ft.rec(b).cell()});
      return true;
    });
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
  ft.for_each_group([&](const auto& key, std::size_t b, std::size_t) {
    faces.push_back(key);
    face_cell.push_back(ft.rec(b).cell());
    return true;
  });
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

/// The boundary surface (faces of exactly one tetrahedron, as their tetrahedra orient them, in
/// key order) and its edges: three per face, sorted by (edge, direction, tetrahedron), the table
/// of check 8 and of boundary_rules_out_hanging.
struct BoundaryTable {
  struct Ridge {
    std::uint64_t key;  // lo << 32 | hi
    bool odd;
    std::uint32_t cell;
    std::uint32_t face;
    std::array<std::uint32_t, 2> edge() const {
      return {static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key)};
    }
    bool operator<(const Ridge& o) const {
      if (key != o.key) return key < o.key;
      if (odd != o.odd) return odd < o.odd;
      return cell != o.cell ? cell < o.cell : face < o.face;
    }
  };
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::uint32_t> cells;
  std::vector<Ridge> ridges;

  explicit BoundaryTable(const FacetTable<3>& ft) {
    ft.for_each_group([&](const auto& key, std::size_t b, std::size_t n) {
      if (n == 1) {
        faces.push_back(ft.oriented(key, ft.rec(b)));
        cells.push_back(ft.rec(b).cell());
      }
      return true;
    });
    ridges.reserve(3 * faces.size());
    for (std::size_t k = 0; k < faces.size(); ++k)
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t a = faces[k][i], b = faces[k][(i + 1) % 3];
        ridges.push_back({a < b ? std::uint64_t(a) << 32 | b : std::uint64_t(b) << 32 | a, a > b,
                          cells[k], static_cast<std::uint32_t>(k)});
      }
    // A total order without ties (the face is unique): the parallel sort gives the same order.
    tbb::parallel_sort(ridges.begin(), ridges.end());
  }
};

/// Check 8 (3D): the boundary faces form a closed, consistently oriented surface.
Validation check_boundary_surface(const BoundaryTable& bt, const Describe<3>& d) {
  const auto& ridges = bt.ridges;
  for (std::size_t b = 0; b < ridges.size();) {
    std::size_t e = b;
    while (e < ridges.size() && ridges[e].key == ridges[b].key) ++e;
    if (e - b != 2 || ridges[b].odd == ridges[b + 1].odd) {
      std::string faces;
      for (std::size_t i = b; i < e; ++i)
        faces += (i > b ? ", " : "") + std::to_string(ridges[i].cell);
      if (e - b != 2)
        return fail("the boundary surface is not closed and manifold: its edge " +
                    d.simplex(ridges[b].edge()) + " is used by " + std::to_string(e - b) +
                    " boundary faces (of tetrahedra " + faces + "), not 2");
      return fail("the boundary surface is inconsistently oriented: its edge " +
                  d.simplex(ridges[b].edge()) +
                  " is used twice in the same direction (boundary faces of tetrahedra " + faces +
                  ")");
    }
    b = e;
  }
  return {};
}

// ---- the boundary surface embedded: two faces meet only in the vertices and edge they share --

using P3 = K::Point_3;
using P2 = K::Point_2;

/// The projections of the points to the first coordinate plane (yz, zx, xy) on which the
/// triangle (p[0], p[1], p[2]) stays non-degenerate; false when there is none.
template <std::size_t N>
bool project(const std::array<P3, N>& p, std::array<P2, N>& q) {
  for (int drop = 0; drop < 3; ++drop) {
    const int i = (drop + 1) % 3, j = (drop + 2) % 3;
    for (std::size_t k = 0; k < N; ++k) q[k] = P2(p[k][i], p[k][j]);
    if (CGAL::orientation(q[0], q[1], q[2]) != CGAL::COLLINEAR) return true;
  }
  return false;
}

/// Triangles u w p and w u q (sharing the edge u w) meet beyond it: they are coplanar with p
/// and q on the same side of u w. The side is decided first in a projection (exact, and cheap
/// when the triangles are coplanar on opposite sides, the common case), so that coplanarity,
/// a degenerate decision, is tested only for pairs that could fold.
bool fold(const P3& u, const P3& w, const P3& p, const P3& q) {
  std::array<P2, 4> r;
  if (!project(std::array<P3, 4>{u, w, p, q}, r)) return true;  // not reached: p is off u w
  if (CGAL::orientation(r[0], r[1], r[3]) != CGAL::orientation(r[0], r[1], r[2])) return false;
  return CGAL::orientation(u, w, p, q) == CGAL::COPLANAR;
}

/// The ray from v through x lies in the closed sector from ray v p to ray v q (counter-clockwise,
/// less than a half-turn).
bool in_sector(const P2& v, const P2& p, const P2& q, const P2& x) {
  return CGAL::orientation(v, p, x) != CGAL::RIGHT_TURN &&
         CGAL::orientation(v, x, q) != CGAL::RIGHT_TURN;
}

/// Coplanar triangles (as 2D projections) a = (q0, q1, q2) and b = (q3, q4, q5) meet other
/// than in their shared vertex q0 = q3 (shared = 1) or at all (shared = 0). Sharing a vertex,
/// they meet beyond it exactly when their angular sectors there overlap, i.e. when a boundary
/// ray of one lies in the other's closed sector.
bool coplanar_meet(const std::array<P2, 6>& q, int shared) {
  if (shared == 0)
    return CGAL::do_intersect(K::Triangle_2(q[0], q[1], q[2]), K::Triangle_2(q[3], q[4], q[5]));
  const P2& v = q[0];
  auto ccw = [&](const P2& x, const P2& y) {
    return CGAL::orientation(v, x, y) == CGAL::LEFT_TURN ? std::pair(x, y) : std::pair(y, x);
  };
  const auto [a1, a2] = ccw(q[1], q[2]);
  const auto [b1, b2] = ccw(q[4], q[5]);
  return in_sector(v, b1, b2, a1) || in_sector(v, b1, b2, a2) || in_sector(v, a1, a2, b1) ||
         in_sector(v, a1, a2, b2);
}

/// Triangles a and b, reordered so that shared vertices come first (a[0] = b[0] for one shared
/// vertex), meet other than in what they share. A plane through one triangle that has the other's
/// free corners strictly on one side separates them; coplanar pairs are decided in a projection.
bool faces_meet(const std::array<P3, 3>& a, const std::array<P3, 3>& b, int shared) {
  const int first = shared;  // the free corners of each start here
  for (int pass = 0; pass < 2; ++pass) {
    const auto& x = pass ? b : a;
    const auto& y = pass ? a : b;
    CGAL::Orientation side = CGAL::COPLANAR;
    bool separated = true;
    for (int k = first; k < 3 && separated; ++k) {
      const CGAL::Orientation o = CGAL::orientation(x[0], x[1], x[2], y[k]);
      if (o == CGAL::COPLANAR || (side != CGAL::COPLANAR && o != side)) separated = false;
      side = o;
    }
    if (separated) return false;
  }
  bool coplanar = true;
  for (int k = first; k < 3; ++k)
    coplanar = coplanar && CGAL::orientation(a[0], a[1], a[2], b[k]) == CGAL::COPLANAR;
  if (coplanar) {
    // The plane that keeps a non-degenerate keeps b, which lies in the same plane.
    std::array<P2, 6> q;
    if (!project(std::array<P3, 6>{a[0], a[1], a[2], b[0], b[1], b[2]}, q)) return true;
    return coplanar_meet(q, shared);
  }
  const K::Triangle_3 ta(a[0], a[1], a[2]), tb(b[0], b[1], b[2]);
  if (shared == 0) return CGAL::do_intersect(ta, tb);
  return CGAL::do_intersect(K::Segment_3(a[1], a[2]), tb) ||
         CGAL::do_intersect(K::Segment_3(b[1], b[2]), ta);
}

/// Boundary faces f and g (distinct) meet other than in the vertices and the edge they share.
bool boundary_faces_meet(const SimplexMesh<3>& m, const std::array<std::uint32_t, 3>& f,
                         const std::array<std::uint32_t, 3>& g) {
  int sf[3] = {-1, -1, -1}, shared = 0;  // sf[i]: the corner of g equal to f[i]
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (f[i] == g[j]) sf[i] = j, ++shared;
  auto pt = [&](std::uint32_t v) { return point<3>(m.vertices[v]); };
  if (shared == 3) return true;
  if (shared == 2) {
    int i = 0;
    while (sf[i] >= 0) ++i;  // f = (u, w, p) from its free corner p
    const std::uint32_t u = f[(i + 1) % 3], w = f[(i + 2) % 3];
    const std::uint32_t q = g[0] != u && g[0] != w ? g[0] : g[1] != u && g[1] != w ? g[1] : g[2];
    return fold(pt(u), pt(w), pt(f[i]), pt(q));
  }
  std::array<P3, 3> a, b;
  if (shared == 1) {
    int i = 0;
    while (sf[i] < 0) ++i;
    const int j = sf[i];
    for (int k = 0; k < 3; ++k) a[k] = pt(f[(i + k) % 3]), b[k] = pt(g[(j + k) % 3]);
  } else {
    for (int k = 0; k < 3; ++k) a[k] = pt(f[k]), b[k] = pt(g[k]);
  }
  return faces_meet(a, b, shared);
}

/// The winding number around `v` of the closed, oriented faces `faces` (outward of their
/// tetrahedra), by the signed crossings of a segment from v to a point beyond their box `box`
/// (lo xyz, hi xyz): exact (CGAL's filtered predicates). `v` must lie on none of the faces. A
/// segment through an edge, a vertex or a face's plane of the faces is degenerate: then other
/// far points are tried; nullopt when eight were degenerate.
std::optional<int> winding_number(const SimplexMesh<3>& m,
                                  const std::vector<std::array<std::uint32_t, 3>>& faces,
                                  const std::array<double, 6>& box, const Vec<3>& v) {
  const auto pv = point<3>(v);
  for (int attempt = 0; attempt < 8; ++attempt) {
    // Beyond the box in x, at irregular heights: degenerate directions are rare, and differ.
    const double span = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2], 1e-300});
    const double f1 = 0.3183098861837907 + 0.1 * attempt, f2 = 0.2718281828459045 - 0.07 * attempt;
    const auto pp = K::Point_3(box[3] + span, box[1] + f1 * (box[4] - box[1]) + 0.01 * span,
                               box[2] + f2 * (box[5] - box[2]) - 0.01 * span);
    int w = 0;
    bool degenerate = false;
    for (const auto& f : faces) {
      const auto a = point<3>(m.vertices[f[0]]), b = point<3>(m.vertices[f[1]]),
                 c = point<3>(m.vertices[f[2]]);
      const CGAL::Orientation o2 = CGAL::orientation(a, b, c, pp);
      const CGAL::Orientation o1 = CGAL::orientation(a, b, c, pv);
      if (o1 == o2 && o1 != CGAL::COPLANAR) continue;              // one side
      if (o1 == CGAL::COPLANAR && o2 != CGAL::COPLANAR) continue;  // meets the plane at v only
      if (o2 == CGAL::COPLANAR) {
        degenerate = true;
        break;
      }
      const CGAL::Orientation e1 = CGAL::orientation(pv, pp, a, b);
      const CGAL::Orientation e2 = CGAL::orientation(pv, pp, b, c);
      const CGAL::Orientation e3 = CGAL::orientation(pv, pp, c, a);
      if (e1 == e2 && e2 == e3 && e1 != CGAL::COPLANAR) {
        w += o1 == CGAL::NEGATIVE ? 1 : -1;  // from behind the outward face to its front
      } else {
        const bool pos = e1 == CGAL::POSITIVE || e2 == CGAL::POSITIVE || e3 == CGAL::POSITIVE;
        const bool neg = e1 == CGAL::NEGATIVE || e2 == CGAL::NEGATIVE || e3 == CGAL::NEGATIVE;
        if (!(pos && neg)) {
          degenerate = true;  // through an edge or a corner
          break;
        }
      }
    }
    if (!degenerate) return w;
  }
  return std::nullopt;
}

/// +1 when the closed faces (outward of their tetrahedra) enclose their region with outward
/// normals (a body), -1 with inward ones (a cavity), from the signed volume and a rounding-error
/// bound on it; 0 when the bound cannot decide.
int enclosure_sign(const SimplexMesh<3>& m,
                   const std::vector<std::array<std::uint32_t, 3>>& faces) {
  const Vec<3>& o = m.vertices[faces[0][0]];
  double volume = 0, bound = 0;
  for (const auto& f : faces) {
    double d[3][3], norm[3];
    for (int i = 0; i < 3; ++i) {
      norm[i] = 0;
      for (int a = 0; a < 3; ++a) {
        d[i][a] = m.vertices[f[i]][a] - o[a];
        norm[i] += std::abs(d[i][a]);
      }
    }
    volume += d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
              d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
              d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
    bound += norm[0] * norm[1] * norm[2];
  }
  // Each term has a relative error of a few units of round-off in the product of its corners'
  // norms (the differences included), and the sum adds at most n of them: a generous bound.
  const double err = 64.0 * (static_cast<double>(faces.size()) + 8) *
                     std::numeric_limits<double>::epsilon() * bound;
  if (std::abs(volume) <= err) return 0;
  // Outward faces: the region behind them has winding number +1 and the signed volume > 0.
  return volume > 0 ? 1 : -1;
}

/// The pairs (i, j) of boxes (lo..., hi...) with box i inside box j, by a sweep along x (only
/// boxes whose x ranges overlap can contain one another); nullopt when more than max_pairs.
template <int D>
std::optional<std::vector<std::pair<std::uint32_t, std::uint32_t>>> contained_boxes(
    const std::vector<std::array<double, 2 * D>>& box, std::size_t max_pairs) {
  auto inside = [&](std::size_t i, std::size_t j) {
    for (int a = 0; a < D; ++a)
      if (box[i][a] < box[j][a] || box[i][D + a] > box[j][D + a]) return false;
    return true;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contained;
  std::vector<std::uint32_t> by_x(box.size());
  for (std::uint32_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](auto x, auto y) { return box[x][0] < box[y][0]; });
  for (std::size_t s = 0; s < by_x.size(); ++s)
    for (std::size_t t = s + 1; t < by_x.size() && box[by_x[t]][0] <= box[by_x[s]][D]; ++t) {
      const std::uint32_t i = by_x[s], j = by_x[t];
      if (inside(i, j)) contained.emplace_back(i, j);
      if (inside(j, i)) contained.emplace_back(j, i);
      if (contained.size() > max_pairs) return std::nullopt;
    }
  return contained;
}

/// True when the edge-connected components of the boundary (`count` of them, union-find
/// `parent` / `root` over the faces `bt.faces`, with boxes `boxes`) keep the number of
/// tetrahedra over every point at 0 or 1 (conformity.h): with N[i][j] the winding number of
/// component j around component i and S_i its sum over j, the count is S_i just outside
/// component i's tetrahedra and S_i + 1 just inside when i is a body, S_i - 1 and S_i when i is
/// a cavity; so S_i <= 0, or S_i = 1 for a cavity, for every i. N[i][j] is 0 unless i's box lies
/// in j's; otherwise one exact ray cast from a vertex of i that j does not use. At most 4096
/// components and 64 contained pairs (more: false).
template <class Box, class Root>
bool components_unnested(const SimplexMesh<3>& m, const BoundaryTable& bt,
                         const std::vector<Box>& boxes, const std::vector<std::uint32_t>& parent,
                         Root& root, std::size_t count) {
  constexpr std::size_t kMaxComponents = 4096, kMaxContained = 64;
  if (count > kMaxComponents) return false;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const std::size_t nb = parent.size();
  std::vector<std::uint32_t> index(nb, 0xffffffffu);  // root -> component number
  std::vector<std::uint32_t> comp(nb);                // face -> component number
  std::vector<std::array<double, 6>> box;             // lo xyz, hi xyz
  for (const Box& fb : boxes) {  // in any order (box_self_intersection_d reorders them)
    const std::uint32_t k = fb.info();
    std::uint32_t& c = index[root(k)];
    if (c == 0xffffffffu) {
      c = static_cast<std::uint32_t>(box.size());
      box.push_back({inf, inf, inf, -inf, -inf, -inf});
    }
    comp[k] = c;
    for (int a = 0; a < 3; ++a) {
      box[c][a] = std::min(box[c][a], fb.min_coord(a));
      box[c][3 + a] = std::max(box[c][3 + a], fb.max_coord(a));
    }
  }
  const auto found = contained_boxes<3>(box, kMaxContained);
  if (!found) return false;
  const auto& contained = *found;
  if (contained.empty()) return true;
  // The faces of each component, and a vertex of each that only it uses.
  std::vector<std::vector<std::array<std::uint32_t, 3>>> faces(box.size());
  constexpr std::uint32_t kNone = 0xffffffffu, kShared = 0xfffffffeu;
  std::vector<std::uint32_t> owner(m.vertices.size(), kNone);
  for (std::uint32_t k = 0; k < nb; ++k) {
    faces[comp[k]].push_back(bt.faces[k]);
    for (auto v : bt.faces[k])
      owner[v] = owner[v] == kNone || owner[v] == comp[k] ? comp[k] : kShared;
  }
  std::vector<std::uint32_t> own(box.size(), kNone);
  for (std::uint32_t v = 0; v < owner.size(); ++v)
    if (owner[v] < kShared && own[owner[v]] == kNone) own[owner[v]] = v;
  std::vector<int> sum(box.size(), 0);
  for (const auto& [i, j] : contained) {
    if (own[i] == kNone) return false;
    const auto w = winding_number(m, faces[j], box[j], m.vertices[own[i]]);
    if (!w) return false;
    sum[i] += *w;
  }
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (sum[i] <= 0) continue;
    if (sum[i] > 1 || enclosure_sign(m, faces[i]) != -1) return false;
  }
  return true;
}

/// True when the boundary surface alone proves that no vertex hangs (check 7 cannot fail):
/// it passed check 8, its faces meet only in the vertices and edges they share (exact; candidate
/// pairs from box_self_intersection_d), and its edge-connected components are one, or not nested
/// but as cavities in bodies (components_unnested). The argument is in conformity.h.
/// O(B log B + K) for B boundary faces and K pairs of touching boxes, plus one ray cast over a
/// component's faces per pair of components whose boxes lie one in the other.
bool boundary_rules_out_hanging(const SimplexMesh<3>& m, const BoundaryTable& bt) {
  const std::size_t nb = bt.faces.size();
  if (nb == 0) return false;
  // One component: union-find over the faces through their shared edges.
  std::vector<std::uint32_t> parent(nb);
  for (std::uint32_t k = 0; k < nb; ++k) parent[k] = k;
  auto root = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t components = nb;
  for (std::size_t i = 0; i + 1 < bt.ridges.size(); i += 2) {
    const std::uint32_t x = root(bt.ridges[i].face), y = root(bt.ridges[i + 1].face);
    if (x != y) parent[x] = y, --components;
  }
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;
  std::vector<Box> boxes;
  boxes.reserve(nb);
  for (std::uint32_t k = 0; k < nb; ++k) {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = hi[a] = m.vertices[bt.faces[k][0]][a];
      for (int i = 1; i < 3; ++i) {
        lo[a] = std::min(lo[a], m.vertices[bt.faces[k][i]][a]);
        hi[a] = std::max(hi[a], m.vertices[bt.faces[k][i]][a]);
      }
    }
    boxes.emplace_back(lo, hi, k);
  }
  // The candidate pairs are tested in parallel batches (only whether any pair meets matters).
  bool meet = false;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> batch;
  constexpr std::size_t kBatch = 1 << 16;
  batch.reserve(kBatch);
  auto test_batch = [&] {
    std::vector<char> hit(parallel::chunk_count(batch.size(), 2048), 0);
    parallel::for_chunks(batch.size(), 2048, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end && !hit[begin / 2048]; ++i)
        hit[begin / 2048] =
            boundary_faces_meet(m, bt.faces[batch[i].first], bt.faces[batch[i].second]);
    });
    meet = meet || std::find(hit.begin(), hit.end(), 1) != hit.end();
    batch.clear();
  };
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const Box& x, const Box& y) {
        if (meet) return;
        batch.emplace_back(x.info(), y.info());
        if (batch.size() == kBatch) test_batch();
      },
      std::ptrdiff_t{1000});
  if (!meet) test_batch();
  if (meet) return false;
  // Several components (embedded, so they meet at most in vertices): nested ones must alternate
  // body / cavity (conformity.h). A few are the case to speed up (separate or linked bodies,
  // cavities); many fall back to the search.
  return components == 1 || components_unnested(m, bt, boxes, parent, root, components);
}

/// Boundary edges e and f (distinct records) meet other than in the endpoint they share: the same
/// edge (both endpoints shared), collinear and overlapping from the shared endpoint, or crossing
/// or touching (exact).
bool boundary_edges_meet(const SimplexMesh<2>& m, const std::array<std::uint32_t, 2>& e,
                         const std::array<std::uint32_t, 2>& f) {
  auto pt = [&](std::uint32_t v) { return point<2>(m.vertices[v]); };
  const int shared = (e[0] == f[0]) + (e[0] == f[1]) + (e[1] == f[0]) + (e[1] == f[1]);
  if (shared == 2) return true;
  if (shared == 1) {
    const std::uint32_t s = e[0] == f[0] || e[0] == f[1] ? e[0] : e[1];
    const auto p = pt(e[0] == s ? e[1] : e[0]), q = pt(f[0] == s ? f[1] : f[0]), ps = pt(s);
    // Only in s unless p, s, q are collinear with p and q on the same side of s.
    return CGAL::collinear(p, ps, q) && !CGAL::collinear_are_ordered_along_line(p, ps, q);
  }
  return CGAL::do_intersect(K::Segment_2(pt(e[0]), pt(e[1])), K::Segment_2(pt(f[0]), pt(f[1])));
}

/// The winding number around v of the closed oriented polygon `edges` (exact: Sunday's crossing
/// rule with exact orientations). v must lie on none of the edges.
int winding_number(const SimplexMesh<2>& m, const std::vector<std::array<std::uint32_t, 2>>& edges,
                   const Vec<2>& v) {
  const auto pv = point<2>(v);
  int w = 0;
  for (const auto& e : edges) {
    const Vec<2>& a = m.vertices[e[0]];
    const Vec<2>& b = m.vertices[e[1]];
    if (a[1] <= v[1]) {
      if (b[1] > v[1] && CGAL::orientation(point<2>(a), point<2>(b), pv) == CGAL::LEFT_TURN) ++w;
    } else if (b[1] <= v[1] &&
               CGAL::orientation(point<2>(a), point<2>(b), pv) == CGAL::RIGHT_TURN) {
      --w;
    }
  }
  return w;
}

/// True when the boundary edges (edges of exactly one triangle, as it orients them, the domain
/// on their left) prove that no vertex hangs (check 7 cannot fail): the 2D form of the 3D
/// certificate (conformity.h). Every boundary vertex starts one boundary edge and ends one, so
/// the boundary is disjoint closed polygons; two boundary edges meet only in the endpoint they
/// share (exact; candidate pairs from box_self_intersection_d); and the polygons are nested only
/// as holes in bodies: with N[i][j] the winding number of polygon j around polygon i (0 unless
/// i's box lies in j's, else exact from a vertex of i) and S_i its sum over j, S_i <= 0 for a
/// counter-clockwise polygon (a body) and S_i <= 1 for a clockwise one (a hole), as in 3D.
/// At most 4096 polygons and 64 pairs of boxes in one another (more: false).
/// O(B log B + K) for B boundary edges and K pairs of touching boxes, plus the winding numbers.
bool boundary_rules_out_hanging(const SimplexMesh<2>& m, const FacetTable<2>& ft) {
  using Edge = std::array<std::uint32_t, 2>;
  std::vector<Edge> edges;
  ft.for_each_group([&](const auto& key, std::size_t b, std::size_t n) {
    if (n == 1) edges.push_back(ft.oriented(key, ft.rec(b)));
    return true;
  });
  const std::size_t nb = edges.size();
  if (nb == 0) return false;
  // One outgoing and one incoming boundary edge at every boundary vertex.
  constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<std::uint32_t> out(m.vertices.size(), kNone);
  std::vector<char> in(m.vertices.size(), 0);
  for (std::uint32_t k = 0; k < nb; ++k) {
    if (out[edges[k][0]] != kNone || in[edges[k][1]]) return false;
    out[edges[k][0]] = k;
    in[edges[k][1]] = 1;
  }
  // Embedded: boundary edges meet only in shared endpoints.
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::uint32_t>;
  std::vector<Box> boxes;
  boxes.reserve(nb);
  for (std::uint32_t k = 0; k < nb; ++k) {
    const Vec<2>& a = m.vertices[edges[k][0]];
    const Vec<2>& b = m.vertices[edges[k][1]];
    double lo[2] = {std::min(a[0], b[0]), std::min(a[1], b[1])};
    double hi[2] = {std::max(a[0], b[0]), std::max(a[1], b[1])};
    boxes.emplace_back(lo, hi, k);
  }
  bool meet = false;
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const Box& x, const Box& y) {
        if (!meet) meet = boundary_edges_meet(m, edges[x.info()], edges[y.info()]);
      },
      std::ptrdiff_t{1000});
  if (meet) return false;
  // The polygons (cycles of `out`), their edges and boxes (lo x, lo y, hi x, hi y).
  constexpr std::size_t kMaxPolygons = 4096, kMaxContained = 64;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<std::uint32_t> poly(nb, kNone);
  std::vector<std::vector<Edge>> polys;
  std::vector<std::array<double, 4>> box;
  for (std::uint32_t k0 = 0; k0 < nb; ++k0) {
    if (poly[k0] != kNone) continue;
    if (polys.size() == kMaxPolygons) return false;
    const auto c = static_cast<std::uint32_t>(polys.size());
    polys.emplace_back();
    box.push_back({inf, inf, -inf, -inf});
    for (std::uint32_t k = k0; poly[k] == kNone; k = out[edges[k][1]]) {
      if (out[edges[k][1]] == kNone) return false;  // not closed (checks 4-5 rule it out)
      poly[k] = c;
      polys[c].push_back(edges[k]);
      const Vec<2>& a = m.vertices[edges[k][0]];
      for (int ax = 0; ax < 2; ++ax) {
        box[c][ax] = std::min(box[c][ax], a[ax]);
        box[c][2 + ax] = std::max(box[c][2 + ax], a[ax]);
      }
    }
  }
  if (polys.size() == 1) return true;
  const auto contained = contained_boxes<2>(box, kMaxContained);
  if (!contained) return false;
  // Embedded polygons share no vertex (one in and one out edge each), so any vertex of i is off
  // j; its winding number is j's around all of i.
  std::vector<int> sum(polys.size(), 0);
  for (const auto& [i, j] : *contained)
    sum[i] += winding_number(m, polys[j], m.vertices[polys[i][0][0]]);
  for (std::size_t i = 0; i < polys.size(); ++i) {
    if (sum[i] <= 0) continue;
    if (sum[i] > 1) return false;
    // Clockwise (a hole)? The turn at the lowest vertex (by x, then y) is the polygon's (exact;
    // collinear there would be an overlap, which the embedding test rejected).
    std::size_t low = 0;
    const auto& p = polys[i];
    for (std::size_t k = 1; k < p.size(); ++k) {
      const Vec<2>& a = m.vertices[p[k][0]];
      const Vec<2>& b = m.vertices[p[low][0]];
      if (a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])) low = k;
    }
    const std::uint32_t prev = p[(low + p.size() - 1) % p.size()][0];
    if (CGAL::orientation(point<2>(m.vertices[prev]), point<2>(m.vertices[p[low][0]]),
                          point<2>(m.vertices[p[low][1]])) != CGAL::RIGHT_TURN)
      return false;
  }
  return true;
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
/// cell and (unless allowed) not interior; marks in `listed` the first record of each group
/// listed.
template <int Dim>
Validation check_listed_boundary(const FacetTable<Dim>& ft, const Describe<Dim>& d,
                                 const ConformityParams& params, std::vector<bool>& listed) {
  using Facet = typename FacetTable<Dim>::Facet;
  const auto& m = ft.m;
  const std::size_t nv = m.vertices.size();
  const char* cname = cell_name<Dim>();
  const char* cnames = cells_name<Dim>();
  listed.assign(ft.size(), false);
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
    const auto [first, count] = ft.find_group(key);
    if (first == FacetTable<Dim>::npos)
      return fail(what + " " + d.simplex(f) + " is not " + (Dim == 2 ? "an edge" : "a face") +
                  " of any " + cname);
    if (listed[first]) {
      std::size_t earlier = 0;  // the entry that listed it first (all before b are valid)
      for (;; ++earlier) {
        Facet k = m.boundary[earlier];
        sort_with_parity(k);
        if (k == key) break;
      }
      return fail(what + " " + d.simplex(f) + " is listed again (first as boundary facet " +
                  std::to_string(earlier) + ")");
    }
    listed[first] = true;
    const auto& r = ft.rec(first);
    if (count == 1 && r.odd() != odd)
      return fail(
          what + " " + d.simplex(f) + " is oriented against its " + cname + " " +
          std::to_string(r.cell()) + ", which uses it as " + d.simplex(ft.oriented(key, r)) +
          (Dim == 2 ? " (the domain must lie to its left)" : " (the normal must point outward)"));
    if (count == 2 && !params.allow_interior_facets)
      return fail(what + " " + d.simplex(f) + " is interior: " + cnames + " " +
                  std::to_string(r.cell()) + " and " + std::to_string(ft.rec(first + 1).cell()) +
                  " share it");
  }
  return {};
}

/// Check 11: every boundary facet of the mesh is in the boundary list.
template <int Dim>
Validation check_complete_boundary(const FacetTable<Dim>& ft, const Describe<Dim>& d,
                                   const std::vector<bool>& listed) {
  Validation out;
  ft.for_each_group([&](const auto& key, std::size_t b, std::size_t n) {
    if (n != 1 || listed[b]) return true;
    const auto& r = ft.rec(b);
    out = fail("boundary " + std::string(facet_name<Dim>()) + " " + d.simplex(ft.oriented(key, r)) +
               " of " + d.cell(r.cell(), false) + " is missing from the boundary list");
    return false;
  });
  return out;
}

/// Checks 1-11 in order; the first violation found. In 3D the geometric search of check 7 runs
/// only when the boundary surface cannot rule hanging vertices out
/// (boundary_rules_out_hanging).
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
  std::optional<BoundaryTable> bt;
  if constexpr (Dim == 3) bt.emplace(ft);
  if (!m.cells.empty()) {
    bool ruled_out = false;
    if constexpr (Dim == 3)
      ruled_out = check_boundary_surface(*bt, d).ok && boundary_rules_out_hanging(m, *bt);
    else
      ruled_out = boundary_rules_out_hanging(m, ft);
    if (!ruled_out) {
      if (Validation v = check_hanging_edges(ft, d, used); !v) return v;
      if constexpr (Dim == 3)
        if (Validation v = check_hanging_faces(ft, d, used); !v) return v;
    }
  }
  if constexpr (Dim == 3)
    if (Validation v = check_boundary_surface(*bt, d); !v) return v;
  if (!params.allow_unreferenced_vertices)
    if (Validation v = check_unreferenced(d, used); !v) return v;
  std::vector<bool> listed;
  if (Validation v = check_listed_boundary(ft, d, params, listed); !v) return v;
  if (!m.boundary.empty() && params.require_complete_boundary)
    if (Validation v = check_complete_boundary(ft, d, listed); !v) return v;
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
