// The 2D mesher (see mesh2d.h): quadtree refinement around the features, templates in the kept
// leaves, CGAL constrained Delaunay refinement of the strip, assembly into one TriMesh.
//
// Sources: de Berg et al. ch. 14 (templates), Ruppert 1995 / Shewchuk 2002 through CGAL's
// Delaunay_mesher_2 (strip). What this implementation adds: the kept/strip split and its
// interface constraints, and the "drop the kept cell behind a split interface edge" loop
// (docs/mesh2d.md, with the measured figures).
#include "treemesh/mesh2d/mesh2d.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_criteria_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "treemesh/core/error.h"
#include "treemesh/mesh2d/feature_refine.h"
#include "treemesh/mesh2d/octilinear.h"
#include "treemesh/mesh2d/quad_templates.h"
#include "treemesh/pslg/input_domain.h"
#include "treemesh/tree/neighbour.h"

namespace treemesh::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VInfo {
  std::uint32_t id = 0xffffffffu;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using VH = CDT::Vertex_handle;

/// CGAL's Delaunay_mesh_size_criteria_2 with a size bound that varies over the plane: a face
/// is imperatively bad when its longest edge exceeds the bound at its centroid, bad when its
/// squared minimum sine is below B (the shape criterion, as CGAL's).
class LocalSizeCriteria : public CGAL::Delaunay_mesh_criteria_2<CDT> {
  using Base = CGAL::Delaunay_mesh_criteria_2<CDT>;

 public:
  /// Edge length bound for the triangle (a, b, c).
  using SizeFn = std::function<double(const K::Point_2&, const K::Point_2&, const K::Point_2&)>;
  LocalSizeCriteria(double B, const SizeFn* size) : Base(B), size_(size) {}

  struct Quality : public std::pair<double, double> {  // (squared min sine, size ratio^2)
    Quality() = default;
    Quality(double sine, double size) : std::pair<double, double>(sine, size) {}
    const double& size() const { return second; }
    const double& sine() const { return first; }
    bool operator<(const Quality& q) const {  // *this is refined before q
      if (size() > 1) return q.size() > 1 ? size() > q.size() : true;
      if (q.size() > 1) return false;
      return sine() < q.sine();
    }
  };

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(double B, const SizeFn* size, const Geom_traits& traits)
        : Base::Is_bad(B, traits), size_(size) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }
    CGAL::Mesh_2::Face_badness operator()(const CDT::Face_handle& fh, Quality& q) const {
      const auto& pa = fh->vertex(0)->point();
      const auto& pb = fh->vertex(1)->point();
      const auto& pc = fh->vertex(2)->point();
      const double a = CGAL::to_double(CGAL::squared_distance(pb, pc));
      const double b = CGAL::to_double(CGAL::squared_distance(pc, pa));
      const double c = CGAL::to_double(CGAL::squared_distance(pa, pb));
      double e[3] = {a, b, c};
      std::sort(e, e + 3);
      q.second = 0;
      const double bound = (*size_)(pa, pb, pc);
      if (std::isfinite(bound) && bound > 0) {
        q.second = e[2] / (bound * bound);
        if (q.size() > 1) {
          q.first = 1;
          return CGAL::Mesh_2::IMPERATIVELY_BAD;
        }
      }
      const double area = 2 * CGAL::to_double(CGAL::area(pa, pb, pc));
      q.first = (area * area) / (e[2] * e[1]);
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    const SizeFn* size_;
  };

  Is_bad is_bad_object() const { return Is_bad(this->bound(), size_, this->traits); }

 private:
  const SizeFn* size_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Vec<2> centre_of(const Box<2>& b) { return {0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1])}; }

/// Mesh vertex ids by exact coordinates: template corners and strip vertices on the interface
/// are the same doubles, so they merge. An open-addressing table (linear probing, load at most
/// 1/2) of the coordinates' bits: one probe of 24 bytes per lookup, no node per vertex (the
/// std::unordered_map it replaces allocated one each and was 8 % of the whole command; Boost
/// 1.74 has no flat map).
class VertexIndex {
 public:
  std::uint32_t id(const Vec<2>& p, std::vector<Vec<2>>& vertices) {
    Slot k;
    std::memcpy(&k.a, &p[0], 8);
    std::memcpy(&k.b, &p[1], 8);
    if (2 * (size_ + 1) > slots_.size()) grow(std::max<std::size_t>(64, 2 * slots_.size()));
    std::size_t i = hash(k) & (slots_.size() - 1);
    for (;; i = (i + 1) & (slots_.size() - 1)) {
      Slot& s = slots_[i];
      if (s.id == kEmpty) break;
      if (s.a == k.a && s.b == k.b) return s.id;
    }
    k.id = static_cast<std::uint32_t>(vertices.size());
    slots_[i] = k;
    ++size_;
    vertices.push_back(p);
    return k.id;
  }
  /// Room for n vertices without rehashing.
  void reserve(std::size_t n) {
    std::size_t cap = 64;
    while (cap < 2 * n) cap *= 2;
    if (cap > slots_.size()) grow(cap);
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  struct Slot {
    std::uint64_t a = 0, b = 0;
    std::uint32_t id = kEmpty;
  };
  static std::size_t hash(const Slot& k) {
    std::uint64_t h = k.a * 0x9E3779B97F4A7C15ull ^ (k.b + 0x632BE59BD9B4E019ull);
    h ^= h >> 32;
    h *= 0xD6E8FEB86659FD93ull;
    h ^= h >> 32;
    return static_cast<std::size_t>(h);
  }
  void grow(std::size_t cap) {
    std::vector<Slot> old(cap);
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.id == kEmpty) continue;
      std::size_t i = hash(s) & (cap - 1);
      while (slots_[i].id != kEmpty) i = (i + 1) & (cap - 1);
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

// Side i of a leaf: 0 bottom (-y), 1 right (+x), 2 top (+y), 3 left (-x); corners i, i+1.
constexpr int kAxis[4] = {1, 0, 1, 0};
constexpr int kSign[4] = {-1, +1, +1, -1};

Vec<2> corner(const Box<2>& b, int i) {
  switch (i & 3) {
    case 0: return b.lo;
    case 1: return {b.hi[0], b.lo[1]};
    case 2: return b.hi;
    default: return {b.lo[0], b.hi[1]};
  }
}

struct InterfaceEdge {
  Vec<2> a, b;
  tree::NodeId kept_leaf;
  int side;        ///< side of the kept leaf it lies on (0..3)
  bool full_side;  ///< the whole side (not a half next to a split neighbour)
};

/// The outer edges of the kept region: sides (or half sides) of kept leaves facing a leaf that
/// is not kept. Half sides where the neighbour across is split (the template has the midpoint).
std::vector<InterfaceEdge> interface_edges(const tree::Quadtree& t, const std::vector<char>& kept,
                                           const std::vector<tree::NodeId>& kept_leaves) {
  std::vector<InterfaceEdge> out;
  for (tree::NodeId n : kept_leaves) {
    const Box<2> b = t.cell(n);
    for (int i = 0; i < 4; ++i) {
      const Vec<2> a = corner(b, i), e = corner(b, i + 1);
      const auto mu = tree::face_neighbour<2>(t, n, kAxis[i], kSign[i]);
      if (!mu) {
        out.push_back({a, e, n, i, true});
        continue;
      }
      if (t.is_leaf(*mu)) {
        if (!kept[*mu]) out.push_back({a, e, n, i, true});
        continue;
      }
      // Same-size neighbour, split: its two children along this side (leaves, by balance).
      const Vec<2> m{0.5 * (a[0] + e[0]), 0.5 * (a[1] + e[1])};
      const double step = 0.25 * (b.hi[0] - b.lo[0]) * kSign[i];  // a quarter cell outwards
      for (const auto& half : {std::pair{a, m}, std::pair{m, e}}) {
        Vec<2> probe{0.5 * (half.first[0] + half.second[0]), 0.5 * (half.first[1] + half.second[1])};
        probe[kAxis[i]] += step;
        const tree::NodeId across = t.locate(probe);
        if (across == tree::kNoNode || !kept[across])
          out.push_back({half.first, half.second, n, i, false});
      }
    }
  }
  return out;
}

/// The parameter and input checks of mesh_pslg.
void check_mesh2d_input(const Pslg& pslg, const Mesh2dParams& params) {
  if (pslg.vertices.empty()) throw InputError("the PSLG has no vertices: nothing to mesh");
  if (!(params.min_angle > 0 && params.min_angle < 35))
    throw ParameterError("min_angle must be in (0, 35) degrees (got " +
                         std::to_string(params.min_angle) + ")");
  if (!(params.disk_factor > 0)) throw ParameterError("disk_factor must be positive");
}

/// The size bound of the refinement: the smallest of max_size, the size function and the
/// regions' area bounds; empty when there is none.
std::function<double(const Vec<2>&)> feature_size_bound(const Mesh2dParams& params,
                                                        const InputDomain& domain) {
  const bool area_bounds = domain.has_area_bounds();
  if (!(params.max_size > 0 || params.size_function || area_bounds)) return {};
  return [&params, &domain, area_bounds](const Vec<2>& c) {
    double s = params.max_size > 0 ? params.max_size : std::numeric_limits<double>::infinity();
    if (params.size_function) s = std::min(s, params.size_function(c));
    if (area_bounds) {
      const auto d = domain.classify(c);
      // A template's largest triangle has area h^2 / 2 (mask 0).
      if (d.inside && d.max_area > 0) s = std::min(s, std::sqrt(2.0 * d.max_area));
    }
    return s;
  };
}

/// Per node: kept (a leaf with no feature within one cell size and its centre in the domain)
/// and the region of a kept leaf.
struct KeptLeaves {
  std::vector<char> kept;
  std::vector<int> region;
};

/// The kept leaves of the refined tree; counts the leaves in `st`.
KeptLeaves keep_leaves(const RefinedQuadtree& rq, const InputDomain& domain, Mesh2dStats& st) {
  const tree::Quadtree& t = rq.tree;
  KeptLeaves k{std::vector<char>(t.node_capacity(), 0), std::vector<int>(t.node_capacity(), 0)};
  t.for_each_leaf([&](tree::NodeId n) {
    ++st.leaves;
    if (!rq.near[n].empty()) return;
    const auto d = domain.classify(centre_of(t.cell(n)));
    if (d.inside) {
      k.kept[n] = 1;
      k.region[n] = d.region;
    }
  });
  return k;
}

/// Strip size: the smaller of the user's bounds and strip_size_factor times the side of the
/// quadtree leaf at the point (the tree already grades with the local feature size).
/// The leaf side is the largest among the leaves holding the centroid and the corners, so that a
/// triangle on an interface edge (as long as its kept cell) is not forced below that length.
LocalSizeCriteria::SizeFn strip_size_bound(const tree::Quadtree& t,
                                           const std::function<double(const Vec<2>&)>& size_bound,
                                           double strip_size_factor) {
  return [&t, &size_bound, strip_size_factor](const K::Point_2& a, const K::Point_2& b,
                                              const K::Point_2& c) {
    const Vec<2> g{(a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3};
    double s = size_bound ? size_bound(g) : std::numeric_limits<double>::infinity();
    double leaf_side = 0;
    // The centroid's leaf; a corner strictly inside its square (the split planes origin +
    // coord * side, as locate compares them) is in the same leaf, without a locate from the root.
    const tree::NodeId gl = t.locate(g);
    double lo[2] = {0, 0}, hi[2] = {0, 0};
    if (gl != tree::kNoNode) {
      const auto& nd = t.node(gl);
      const double h = t.side(nd.level);
      leaf_side = h;
      for (int ax = 0; ax < 2; ++ax) {
        lo[ax] = t.origin()[ax] + static_cast<double>(nd.coord[ax]) * h;
        hi[ax] = t.origin()[ax] + static_cast<double>(nd.coord[ax] + 1) * h;
      }
    }
    for (const Vec<2>& p : {Vec<2>{a.x(), a.y()}, Vec<2>{b.x(), b.y()}, Vec<2>{c.x(), c.y()}}) {
      if (gl != tree::kNoNode && lo[0] < p[0] && p[0] < hi[0] && lo[1] < p[1] && p[1] < hi[1])
        continue;
      const tree::NodeId leaf = t.locate(p);
      if (leaf != tree::kNoNode) leaf_side = std::max(leaf_side, t.side(t.node(leaf).level));
    }
    if (leaf_side > 0) s = std::min(s, strip_size_factor * leaf_side);
    return s;
  };
}

/// The strip's triangulation and what the last round left: the kept leaves, the interface
/// edges (and the halves of those split at their midpoint) and the template midpoints from
/// split sides.
struct Strip {
  CDT cdt;
  std::vector<tree::NodeId> kept_leaves;
  std::vector<std::pair<VH, VH>> iface, iface_halves;
  std::vector<int> extra_mask;  // template midpoints from split sides
};

/// Inserts the input vertices and segments, then the interface edges as constraints (their
/// handles in `iface`).
void insert_constraints(CDT& cdt, const Pslg& input, const std::vector<InterfaceEdge>& edges,
                        std::vector<std::pair<VH, VH>>& iface) {
  std::vector<VH> vh;
  vh.reserve(input.vertices.size());
  for (const auto& v : input.vertices) vh.push_back(cdt.insert(K::Point_2(v[0], v[1])));
  for (const auto& s : input.segments)
    if (vh[s[0]] != vh[s[1]]) cdt.insert_constraint(vh[s[0]], vh[s[1]]);
  iface.clear();
  iface.reserve(edges.size());
  for (const auto& e : edges) {
    const VH a = cdt.insert(K::Point_2(e.a[0], e.a[1]));
    const VH b = cdt.insert(K::Point_2(e.b[0], e.b[1]));
    cdt.insert_constraint(a, b);
    iface.emplace_back(a, b);
  }
}

/// Domain marks: components across unconstrained edges, classified by one face each.
void mark_domain(CDT& cdt, const tree::Quadtree& t, const std::vector<char>& kept,
                 const InputDomain& domain) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
  std::set<CDT::Face_handle> visited;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (visited.count(f)) continue;
    const auto& a = f->vertex(0)->point();
    const auto& b = f->vertex(1)->point();
    const auto& c = f->vertex(2)->point();
    const Vec<2> g{(a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3};
    const tree::NodeId leaf = t.locate(g);
    const bool in = !(leaf != tree::kNoNode && kept[leaf]) && domain.classify(g).inside;
    std::vector<CDT::Face_handle> stack{f};
    visited.insert(f);
    while (!stack.empty()) {
      auto h = stack.back();
      stack.pop_back();
      h->set_in_domain(in);
      for (int i = 0; i < 3; ++i) {
        auto nb = h->neighbor(i);
        if (h->is_constrained(i) || cdt.is_infinite(nb) || visited.count(nb)) continue;
        visited.insert(nb);
        stack.push_back(nb);
      }
    }
  }
}

/// Delaunay refinement of the marked faces, step by step, with a budget: refinement near very
/// small input angles may not end.
void refine_strip(CDT& cdt, double B, const LocalSizeCriteria::SizeFn& strip_size,
                  double min_angle) {
  CGAL::Delaunay_mesher_2<CDT, LocalSizeCriteria> mesher(cdt, LocalSizeCriteria(B, &strip_size));
  mesher.init(true);
  const std::size_t budget = 64 * cdt.number_of_vertices() + 2000000;
  std::size_t steps = 0;
  while (!mesher.is_refinement_done()) {
    mesher.step_by_step_refine_mesh();
    if ((++steps & 0xffff) == 0 && cdt.number_of_vertices() > budget)
      throw InputError("the strip refinement does not terminate (over " + std::to_string(budget) +
                       " vertices): input angles or features too small for a minimum angle of " +
                       std::to_string(min_angle) + " degrees; lower min_angle");
  }
}

/// Interface edges must survive unsplit, or split once at their exact midpoint when they
/// are a whole side (the kept leaf's template then takes that midpoint: mask bit, halves in
/// iface_halves); else the kept leaf behind joins the strip: returned (perhaps repeated).
std::vector<tree::NodeId> leaves_behind_split_edges(Strip& s,
                                                    const std::vector<InterfaceEdge>& edges) {
  CDT& cdt = s.cdt;
  std::fill(s.extra_mask.begin(), s.extra_mask.end(), 0);
  s.iface_halves.clear();
  std::vector<tree::NodeId> to_drop;
  for (std::size_t k = 0; k < s.iface.size(); ++k) {
    const auto [a, b] = s.iface[k];
    if (cdt.is_edge(a, b)) continue;
    const InterfaceEdge& e = edges[k];
    if (e.full_side) {
      const K::Point_2 mid(0.5 * (e.a[0] + e.b[0]), 0.5 * (e.a[1] + e.b[1]));
      VH m;
      auto vc = cdt.incident_vertices(a), done = vc;
      if (vc != nullptr) do {
          if (!cdt.is_infinite(vc) && vc->point() == mid) m = vc;
        } while (++vc != done);
      if (m != VH() && cdt.is_edge(m, b)) {
        s.extra_mask[e.kept_leaf] |= 1 << e.side;
        s.iface_halves.emplace_back(a, m);
        s.iface_halves.emplace_back(m, b);
        continue;
      }
    }
    to_drop.push_back(e.kept_leaf);
  }
  return to_drop;
}

/// Strip: constrained Delaunay refinement between the kept region and the input, in rounds
/// until every interface edge survives (kept leaves behind split ones dropped from `kept`).
void mesh_strip(Strip& s, const Pslg& input, const InputDomain& domain, const tree::Quadtree& t,
                std::vector<char>& kept, const Mesh2dParams& params,
                const LocalSizeCriteria::SizeFn& strip_size, Mesh2dStats& st) {
  const double B = std::pow(std::sin(params.min_angle * M_PI / 180.0), 2);
  for (int round = 1;; ++round) {
    if (params.progress) params.progress({"strip", std::uint64_t(round), 0});
    st.rounds = round;
    s.kept_leaves.clear();
    t.for_each_leaf([&](tree::NodeId n) {
      if (kept[n]) s.kept_leaves.push_back(n);
    });
    s.cdt.clear();
    const auto edges = interface_edges(t, kept, s.kept_leaves);
    insert_constraints(s.cdt, input, edges, s.iface);
    mark_domain(s.cdt, t, kept, domain);
    refine_strip(s.cdt, B, strip_size, params.min_angle);
    std::size_t dropped = 0;
    for (tree::NodeId n : leaves_behind_split_edges(s, edges))
      if (kept[n]) {
        kept[n] = 0;
        ++dropped;
      }
    st.dropped_leaves += dropped;
    if (dropped == 0) break;
    if (round >= params.max_rounds)
      throw Error("strip meshing did not settle after " + std::to_string(round) +
                  " rounds (interface edges keep being split)");
  }
}

/// The templates of the kept leaves (with the midpoints of split interface sides) into m.
void add_template_cells(TriMesh& m, VertexIndex& index, const tree::Quadtree& t, const Strip& s,
                        const std::vector<int>& leaf_region, Mesh2dStats& st) {
  std::vector<Triangle2> tris;
  for (tree::NodeId n : s.kept_leaves) {
    tris.clear();
    template_triangles(midpoint_mask(t, n) | s.extra_mask[n], t.cell(n), tris);
    for (const auto& tr : tris) {
      m.cells.push_back({index.id(tr[0], m.vertices), index.id(tr[1], m.vertices),
                         index.id(tr[2], m.vertices)});
      m.cell_region.push_back(leaf_region[n]);
    }
    st.template_triangles += tris.size();
  }
}

/// Marker of a boundary edge: the input segment nearest the edge's midpoint among the leaf's
/// near features.
int nearest_segment_marker(const RefinedQuadtree& rq, const Pslg& input, const Vec<2>& mid) {
  const tree::Quadtree& t = rq.tree;
  const std::size_t nv = input.vertices.size();
  int marker = 0;
  const tree::NodeId leaf = t.locate(mid);
  double best = std::numeric_limits<double>::infinity();
  if (leaf != tree::kNoNode) {
    for (auto feat : rq.near[leaf]) {
      if (feat < nv) continue;
      const std::size_t s = feat - nv;
      const auto& p0 = input.vertices[input.segments[s][0]];
      const auto& p1 = input.vertices[input.segments[s][1]];
      const double dx = p1[0] - p0[0], dy = p1[1] - p0[1];
      const double len2 = dx * dx + dy * dy;
      double tt = len2 > 0 ? ((mid[0] - p0[0]) * dx + (mid[1] - p0[1]) * dy) / len2 : 0;
      tt = std::clamp(tt, 0.0, 1.0);
      const double ex = p0[0] + tt * dx - mid[0], ey = p0[1] + tt * dy - mid[1];
      const double d2 = ex * ex + ey * ey;
      if (d2 < best) {
        best = d2;
        marker = s < input.segment_markers.size() ? input.segment_markers[s] : 0;
      }
    }
  }
  return marker;
}

/// The strip's triangles in the domain into m, and its constrained edges other than interface
/// edges as boundary edges (interior segments once).
void add_strip_cells(TriMesh& m, VertexIndex& index, Strip& s, const RefinedQuadtree& rq,
                     const Pslg& input, const InputDomain& domain, Mesh2dStats& st) {
  CDT& cdt = s.cdt;
  std::set<std::pair<VH, VH>> iface_set;
  for (const auto* list : {&s.iface, &s.iface_halves})
    for (const auto& [a, b] : *list) iface_set.insert(a < b ? std::pair{a, b} : std::pair{b, a});
  auto vid = [&](VH v) {
    if (v->info().id == 0xffffffffu)
      v->info().id = index.id({v->point().x(), v->point().y()}, m.vertices);
    return v->info().id;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    const auto& a = f->vertex(0)->point();
    const auto& b = f->vertex(1)->point();
    const auto& c = f->vertex(2)->point();
    m.cells.push_back({vid(f->vertex(0)), vid(f->vertex(1)), vid(f->vertex(2))});
    m.cell_region.push_back(
        domain.classify({(a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3}).region);
    ++st.strip_triangles;
    for (int i = 0; i < 3; ++i) {
      if (!f->is_constrained(i)) continue;
      VH u = f->vertex(CDT::ccw(i)), w = f->vertex(CDT::cw(i));
      if (iface_set.count(u < w ? std::pair{u, w} : std::pair{w, u})) continue;
      auto g = f->neighbor(i);
      const bool other_in = !cdt.is_infinite(g) && g->is_in_domain();
      if (other_in && &*g < &*f) continue;  // interior segment: once
      const Vec<2> mid{0.5 * (u->point().x() + w->point().x()), 0.5 * (u->point().y() + w->point().y())};
      const int marker = nearest_segment_marker(rq, input, mid);
      m.boundary.push_back({vid(u), vid(w)});
      m.boundary_marker.push_back(marker);
    }
  }
}

}  // namespace

Pslg pslg_for_points(const std::vector<Vec<2>>& points, double margin) {
  if (points.empty()) throw InputError("empty point set: nothing to mesh");
  Pslg p;
  p.vertices = points;
  Box<2> b{points[0], points[0]};
  for (const auto& q : points)
    for (int a = 0; a < 2; ++a) {
      b.lo[a] = std::min(b.lo[a], q[a]);
      b.hi[a] = std::max(b.hi[a], q[a]);
    }
  double ext = std::max(b.hi[0] - b.lo[0], b.hi[1] - b.lo[1]);
  if (!(ext > 0)) ext = 1;
  const double g = margin * ext;
  const std::uint32_t base = static_cast<std::uint32_t>(p.vertices.size());
  p.vertices.push_back({b.lo[0] - g, b.lo[1] - g});
  p.vertices.push_back({b.hi[0] + g, b.lo[1] - g});
  p.vertices.push_back({b.hi[0] + g, b.hi[1] + g});
  p.vertices.push_back({b.lo[0] - g, b.hi[1] + g});
  for (std::uint32_t i = 0; i < 4; ++i) {
    p.segments.push_back({base + i, base + (i + 1) % 4});
    p.segment_markers.push_back(1);
  }
  p.vertex_markers.assign(p.vertices.size(), 0);
  return p;
}

TriMesh mesh_pslg(const Pslg& pslg, const Mesh2dParams& params, Mesh2dStats* stats_out) {
  check_mesh2d_input(pslg, params);
  Mesh2dStats st;
  auto t0 = std::chrono::steady_clock::now();

  // -c: the hull edges become segments, so the refinement sees them as features.
  const Pslg hulled = params.convex_hull ? close_with_convex_hull(pslg) : Pslg{};
  const Pslg& input = params.convex_hull ? hulled : pslg;
  const InputDomain domain(input, false);

  // 1. Quadtree refined around the features, face balanced.
  FeatureRefineParams fr;
  fr.disk_factor = params.disk_factor;
  fr.size_bound = feature_size_bound(params, domain);
  if (params.exact && is_octilinear_integer(input)) {
    if (params.progress) params.progress({"refine", 0, 0});
    TriMesh m = mesh_octilinear(input, domain, params.max_size, fr.size_bound, &st);
    st.exact = true;
    if (stats_out) *stats_out = st;
    return m;
  }
  fr.inside = [&](const Vec<2>& c) { return domain.classify(c).inside; };
  if (params.progress) params.progress({"refine", 0, 0});
  RefinedQuadtree rq = refine_around_features(input, fr);
  const tree::Quadtree& t = rq.tree;
  st.depth = t.depth();

  // 2. Kept leaves: no feature within one cell size, centre in the domain.
  KeptLeaves kl = keep_leaves(rq, domain, st);
  st.refine_s = seconds_since(t0);

  // 3. Strip: constrained Delaunay refinement between the kept region and the input.
  const LocalSizeCriteria::SizeFn strip_size =
      strip_size_bound(t, fr.size_bound, params.strip_size_factor);
  Strip strip;
  strip.extra_mask.assign(t.node_capacity(), 0);
  auto t1 = std::chrono::steady_clock::now();
  mesh_strip(strip, input, domain, t, kl.kept, params, strip_size, st);
  st.kept_leaves = strip.kept_leaves.size();
  st.strip_s = seconds_since(t1);

  // 4. Assembly.
  auto t2 = std::chrono::steady_clock::now();
  TriMesh m;
  VertexIndex index;
  // About one corner per kept leaf plus the midpoints of its split sides, and the strip's.
  index.reserve(input.vertices.size() + 2 * strip.kept_leaves.size() +
                strip.cdt.number_of_vertices());
  for (const auto& v : input.vertices) index.id(v, m.vertices);  // input vertices keep their ids
  add_template_cells(m, index, t, strip, kl.region, st);
  add_strip_cells(m, index, strip, rq, input, domain, st);
  compact_vertices(m);  // input vertices in holes or outside are used by no triangle
  st.assemble_s = seconds_since(t2);
  if (stats_out) *stats_out = st;
  return m;
}

}  // namespace treemesh::mesh
