// de Berg's exact quadtree mesher for octilinear integer input (octilinear.h).
#include "treemesh/mesh2d/octilinear.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "treemesh/core/error.h"
#include "treemesh/core/segment_box.h"
#include "treemesh/mesh2d/mesh2d.h"
#include "treemesh/mesh2d/quad_templates.h"
#include "treemesh/tree/balance.h"

namespace treemesh::mesh {

namespace {

bool is_integer(double x) { return std::isfinite(x) && std::floor(x) == x && std::abs(x) < 0x1p30; }

/// The segments by supporting line: horizontal y = k, vertical x = k, x - y = k, x + y = k.
/// A point query returns a segment whose relative interior holds the point (exact: all values
/// are dyadic and small).
class SegmentLines {
 public:
  explicit SegmentLines(const Pslg& p) : p_(p) {
    for (std::size_t s = 0; s < p.segments.size(); ++s) {
      const Vec<2>& a = p.vertices[p.segments[s][0]];
      const Vec<2>& e = p.vertices[p.segments[s][1]];
      const int kind = line_kind(a, e);
      lines_[kind][key(kind, a)].push_back(s);
    }
  }
  /// A segment holding q in its relative interior, of the given kinds (bit mask), or -1.
  long find(const Vec<2>& q, int kinds = 15) const {
    for (int kind = 0; kind < 4; ++kind) {
      if (!(kinds & (1 << kind))) continue;
      const auto it = lines_[kind].find(key(kind, q));
      if (it == lines_[kind].end()) continue;
      for (std::size_t s : it->second) {
        const Vec<2>& a = p_.vertices[p_.segments[s][0]];
        const Vec<2>& e = p_.vertices[p_.segments[s][1]];
        bool inside = true;
        for (int ax = 0; ax < 2; ++ax) {
          const double lo = std::min(a[ax], e[ax]), hi = std::max(a[ax], e[ax]);
          inside = inside && (lo == hi ? q[ax] == lo : (q[ax] > lo && q[ax] < hi));
        }
        if (inside) return static_cast<long>(s);
      }
    }
    return -1;
  }
  /// +1 for an x - y = k segment (rising), -1 for x + y = k (falling), 0 otherwise.
  int slope(long s) const {
    const Vec<2>& a = p_.vertices[p_.segments[s][0]];
    const Vec<2>& e = p_.vertices[p_.segments[s][1]];
    const int kind = line_kind(a, e);
    return kind == 2 ? +1 : kind == 3 ? -1 : 0;
  }

 private:
  static int line_kind(const Vec<2>& a, const Vec<2>& e) {
    if (a[1] == e[1]) return 0;
    if (a[0] == e[0]) return 1;
    return (e[0] - a[0]) == (e[1] - a[1]) ? 2 : 3;
  }
  static double key(int kind, const Vec<2>& q) {
    switch (kind) {
      case 0: return q[1];
      case 1: return q[0];
      case 2: return q[0] - q[1];
      default: return q[0] + q[1];
    }
  }
  const Pslg& p_;
  std::map<double, std::vector<std::size_t>> lines_[4];
};

/// The empty quadtree over the input's bounding square (side a power of two), with its depth
/// limit in `depth`.
tree::Quadtree root_quadtree(const Pslg& p, int& depth) {
  Vec<2> lo = p.vertices[0], hi = p.vertices[0];
  for (const auto& v : p.vertices)
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  double side = 1;
  while (side < std::max(hi[0] - lo[0], hi[1] - lo[1])) side *= 2;
  depth = std::min(40, tree::Quadtree::max_representable_depth(lo, side));
  return tree::Quadtree::build(std::vector<Vec<2>>{}, lo, side,
                               {.capacity = 1, .max_depth = depth});
}

/// Refinement with candidate lists (feature f < #V: vertex f, else segment f - #V): cells
/// touching a feature go down to side 1, the size bound anywhere as far as it asks.
void refine_to_features(tree::Quadtree& t, const Pslg& p, int depth,
                        const std::function<double(const Vec<2>&)>& size_bound) {
  const std::uint32_t nv = static_cast<std::uint32_t>(p.vertices.size());
  const std::uint32_t nf = nv + static_cast<std::uint32_t>(p.segments.size());
  auto meets_feature = [&](const Box<2>& b, std::uint32_t f) {
    if (f < nv) return b.contains(p.vertices[f]);
    const auto& s = p.segments[f - nv];
    return segment_meets_box<2>(p.vertices[s[0]], p.vertices[s[1]], b);
  };
  struct Item {
    tree::NodeId n;
    std::vector<std::uint32_t> cand;
  };
  std::vector<Item> stack;
  {
    std::vector<std::uint32_t> all(nf);
    for (std::uint32_t f = 0; f < nf; ++f) all[f] = f;
    stack.push_back({t.root(), std::move(all)});
  }
  while (!stack.empty()) {
    Item it = std::move(stack.back());
    stack.pop_back();
    const Box<2> b = t.cell(it.n);
    const double h = b.hi[0] - b.lo[0];
    const Vec<2> c{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1])};
    const bool split = (!it.cand.empty() && h > 1) || (size_bound && h > size_bound(c));
    if (!split) continue;
    if (t.node(it.n).level >= depth)
      throw InputError("size bound too small near " + std::to_string(c[0]) + ", " +
                       std::to_string(c[1]) + ": the quadtree reached depth " +
                       std::to_string(depth));
    const tree::NodeId first = t.split(it.n);
    for (int k = 0; k < 4; ++k) {
      const Box<2> cb = t.cell(first + k);
      std::vector<std::uint32_t> cand;
      for (auto f : it.cand)
        if (meets_feature(cb, f)) cand.push_back(f);
      stack.push_back({first + k, std::move(cand)});
    }
  }
}

/// The centre of leaf n's cell.
Vec<2> centre_of(const tree::Quadtree& t, tree::NodeId n) {
  const Box<2> b = t.cell(n);
  return Vec<2>{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1])};
}

/// A leaf that a diagonal segment crosses (then as its diagonal, through its centre) is split
/// along it, which needs a leaf without side midpoints: split such leaves until none has any.
void split_crossed_leaves(tree::Quadtree& t, const SegmentLines& lines, int depth) {
  for (;;) {
    tree::balance(t, {.kind = tree::BalanceKind::face});
    std::vector<tree::NodeId> crossed;
    t.for_each_leaf([&](tree::NodeId n) {
      if (lines.find(centre_of(t, n), 0b1100) >= 0 && midpoint_mask(t, n) != 0)
        crossed.push_back(n);
    });
    if (crossed.empty()) break;
    for (tree::NodeId n : crossed) {
      if (t.node(n).level >= depth)
        throw InputError("exact mode: the quadtree reached depth " + std::to_string(depth));
      t.split(n);
    }
  }
}

/// Counts of the template pass.
struct TemplateCounts {
  std::size_t leaves = 0, kept = 0, tris_total = 0;
};

/// The leaves' templates (a falling diagonal split along it), triangles inside the domain
/// kept; the input vertices first, keeping their ids.
TriMesh template_mesh(const tree::Quadtree& t, const Pslg& p, const SegmentLines& lines,
                      const InputDomain& domain, TemplateCounts& counts) {
  TriMesh m;
  std::map<std::pair<double, double>, std::uint32_t> index;
  auto vid = [&](const Vec<2>& x) {
    auto [it, fresh] = index.try_emplace({x[0], x[1]}, static_cast<std::uint32_t>(m.vertices.size()));
    if (fresh) m.vertices.push_back(x);
    return it->second;
  };
  for (const auto& v : p.vertices) vid(v);
  std::vector<Triangle2> tris;
  t.for_each_leaf([&](tree::NodeId n) {
    ++counts.leaves;
    const Box<2> b = t.cell(n);
    tris.clear();
    const long d = lines.find(centre_of(t, n), 0b1100);
    if (d >= 0 && lines.slope(d) < 0) {
      const Vec<2> c1{b.hi[0], b.lo[1]}, c3{b.lo[0], b.hi[1]};
      tris.push_back({b.lo, c1, c3});
      tris.push_back({c1, b.hi, c3});
    } else {
      template_triangles(midpoint_mask(t, n), b, tris);  // mask 0: the c0-c2 diagonal
    }
    bool any = false;
    for (const auto& tr : tris) {
      const Vec<2> g{(tr[0][0] + tr[1][0] + tr[2][0]) / 3, (tr[0][1] + tr[1][1] + tr[2][1]) / 3};
      const DomainPoint dp = domain.classify(g);
      if (!dp.inside) continue;
      m.cells.push_back({vid(tr[0]), vid(tr[1]), vid(tr[2])});
      m.cell_region.push_back(dp.region);
      any = true;
      ++counts.tris_total;
    }
    counts.kept += any;
  });
  return m;
}

/// Boundary: edges of one kept triangle, and input segments inside the domain (once).
void add_boundary(TriMesh& m, const Pslg& p, const SegmentLines& lines) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;  // directed edge -> count
  for (const auto& c : m.cells)
    for (int i = 0; i < 3; ++i) ++uses[{c[i], c[(i + 1) % 3]}];
  for (const auto& c : m.cells)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = c[i], b = c[(i + 1) % 3];
      const bool twin = uses.count({b, a}) > 0;
      const Vec<2>& x = m.vertices[a];
      const Vec<2>& y = m.vertices[b];
      const long seg = lines.find({0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1])});
      if (twin && (seg < 0 || a > b)) continue;
      const int marker = seg < 0 || static_cast<std::size_t>(seg) >= p.segment_markers.size()
                             ? 0
                             : p.segment_markers[seg];
      m.boundary.push_back({a, b});
      m.boundary_marker.push_back(marker);
    }
}

}  // namespace

bool is_octilinear_integer(const Pslg& p) {
  for (const auto& v : p.vertices)
    if (!is_integer(v[0]) || !is_integer(v[1])) return false;
  for (const auto& s : p.segments) {
    const double dx = std::abs(p.vertices[s[1]][0] - p.vertices[s[0]][0]);
    const double dy = std::abs(p.vertices[s[1]][1] - p.vertices[s[0]][1]);
    if (!(dx == 0 || dy == 0 || dx == dy)) return false;
  }
  return !p.vertices.empty();
}

TriMesh mesh_octilinear(const Pslg& p, const InputDomain& domain, double max_size,
                        const std::function<double(const Vec<2>&)>& size_bound,
                        Mesh2dStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  int depth = 0;
  tree::Quadtree t = root_quadtree(p, depth);
  (void)max_size;  // part of size_bound; features refine to side 1 whatever it is
  refine_to_features(t, p, depth, size_bound);
  const SegmentLines lines(p);
  split_crossed_leaves(t, lines, depth);
  TemplateCounts counts;
  TriMesh m = template_mesh(t, p, lines, domain, counts);
  add_boundary(m, p, lines);
  compact_vertices(m);
  if (m.cells.empty()) throw InputError("the domain is empty: no cell lies inside the segments");
  if (stats) {
    stats->leaves = counts.leaves;
    stats->kept_leaves = counts.kept;
    stats->template_triangles = counts.tris_total;
    stats->depth = t.depth();
    stats->refine_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return m;
}

}  // namespace treemesh::mesh
