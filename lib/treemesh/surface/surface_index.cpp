// Spatial queries on the input surface (surface_index.h): one CGAL AABB tree over a Surface_mesh
// built from the triangle soup, shared by the inside test, box and segment queries.
#include "treemesh/surface/surface_index.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "treemesh/core/error.h"

namespace treemesh::mesh {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SM>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Side = CGAL::Side_of_triangle_mesh<SM, K, CGAL::Default, Tree>;
K::Point_3 pt(const Vec<3>& p) { return {p[0], p[1], p[2]}; }

/// Whether the triangles form an oriented 2-manifold (with or without boundary), what CGAL's
/// is_polygon_soup_a_polygon_mesh decides, in linear time (quadratic in the vertex degrees): three
/// distinct, existing vertices per triangle, each directed edge used once, and around each vertex
/// the link edges (b -> c for a triangle (v, b, c)) form one path or one cycle (no two fans meeting
/// at a vertex).
bool oriented_manifold(const TriangleSurface& s) {
  const std::size_t nv = s.vertices.size(), nt = s.triangles.size();
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const auto& t : s.triangles)
    for (int i = 0; i < 3; ++i) {
      if (t[i] >= nv || t[i] == t[(i + 1) % 3]) return false;
      ++start[t[i] + 1];
    }
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  // Link edges per vertex (counting sort): at t[i], the edge t[i+1] -> t[i+2].
  std::vector<std::array<std::uint32_t, 2>> link(3 * nt);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& t : s.triangles)
    for (int i = 0; i < 3; ++i) link[fill[t[i]]++] = {t[(i + 1) % 3], t[(i + 2) % 3]};
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t b = start[v], e = start[v + 1], deg = e - b;
    // A link source b at v is the directed edge v -> b: each directed edge is used once exactly
    // when no vertex has a source twice. Then the targets are unique too (a target c at v is the
    // edge c -> v, a source at c), so the links are disjoint paths and cycles; one of them must
    // hold all deg edges. Start at a path's first edge if any.
    for (std::uint32_t i = b; i < e; ++i)
      for (std::uint32_t j = b; j < i; ++j)
        if (link[j][0] == link[i][0]) return false;
    std::uint32_t first = b;
    for (std::uint32_t i = b; i < e; ++i) {
      bool has_pred = false;
      for (std::uint32_t j = b; j < e && !has_pred; ++j) has_pred = link[j][1] == link[i][0];
      if (!has_pred) {
        first = i;
        break;
      }
    }
    std::uint32_t count = 1, cur = first;
    for (;;) {
      std::uint32_t next = e;
      for (std::uint32_t j = b; j < e; ++j)
        if (link[j][0] == link[cur][1]) next = j;
      if (next == e || next == first) break;
      cur = next;
      if (++count > deg) return false;
    }
    if (count != deg) return false;
  }
  return true;
}
}  // namespace

struct SurfaceIndex::Impl {
  SM mesh;
  std::vector<std::size_t> face_to_triangle;
  Tree tree;
  std::unique_ptr<Side> side;
};

SurfaceIndex::~SurfaceIndex() = default;
SurfaceIndex::SurfaceIndex(SurfaceIndex&&) noexcept = default;

SurfaceIndex::SurfaceIndex(const TriangleSurface& s) : impl_(std::make_unique<Impl>()) {
  std::vector<K::Point_3> points;
  points.reserve(s.vertices.size());
  for (const auto& v : s.vertices) points.push_back(pt(v));
  if (!oriented_manifold(s))
    throw InputError((s.source.empty() ? std::string("surface") : s.source) +
                     ": the triangles do not form an oriented manifold surface (non-manifold or "
                     "inconsistently oriented edges)");
  // Faces one by one (triangle k is face k); CGAL's soup conversion if an order of faces that
  // Surface_mesh::add_face cannot link ever comes up (it is 5-8x slower on large surfaces).
  SM& sm = impl_->mesh;
  sm.reserve(static_cast<SM::size_type>(points.size()),
             static_cast<SM::size_type>(3 * s.triangles.size() / 2),
             static_cast<SM::size_type>(s.triangles.size()));
  for (const auto& p : points) sm.add_vertex(p);
  bool linked = true;
  for (const auto& t : s.triangles)
    if (sm.add_face(SM::Vertex_index(t[0]), SM::Vertex_index(t[1]), SM::Vertex_index(t[2])) ==
        SM::null_face()) {
      linked = false;
      break;
    }
  if (!linked) {
    sm.clear();
    std::vector<std::vector<std::size_t>> polys;
    polys.reserve(s.triangles.size());
    for (const auto& t : s.triangles) polys.push_back({t[0], t[1], t[2]});
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polys, sm);
  }
  // Surface_mesh faces are created in soup order.
  impl_->tree.insert(faces(impl_->mesh).first, faces(impl_->mesh).second, impl_->mesh);
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->side = std::make_unique<Side>(impl_->tree);
}

int SurfaceIndex::side(const Vec<3>& p) const {
  const CGAL::Bounded_side b = (*impl_->side)(pt(p));
  return b == CGAL::ON_BOUNDED_SIDE ? 1 : b == CGAL::ON_UNBOUNDED_SIDE ? -1 : 0;
}

bool SurfaceIndex::meets(const Box<3>& b) const {
  return impl_->tree.do_intersect(
      K::Iso_cuboid_3(pt(b.lo), pt(b.hi)));
}

double SurfaceIndex::first_crossing(const Vec<3>& in, const Vec<3>& out) const {
  const K::Segment_3 seg(pt(in), pt(out));
  std::vector<Tree::Intersection_and_primitive_id<K::Segment_3>::Type> hits;
  impl_->tree.all_intersections(seg, std::back_inserter(hits));
  const double len2 = CGAL::to_double(seg.squared_length());
  double best = std::numeric_limits<double>::infinity();
  for (const auto& h : hits) {
    K::Point_3 q;
    if (const auto* p = boost::get<K::Point_3>(&h.first)) {
      q = *p;
    } else if (const auto* s2 = boost::get<K::Segment_3>(&h.first)) {
      // Coplanar overlap: its end nearer to `in`.
      q = CGAL::squared_distance(pt(in), s2->source()) < CGAL::squared_distance(pt(in), s2->target())
              ? s2->source()
              : s2->target();
    } else {
      continue;
    }
    best = std::min(best, std::sqrt(CGAL::to_double(CGAL::squared_distance(pt(in), q)) / len2));
  }
  return std::isfinite(best) ? best : 0.5;
}

double SurfaceIndex::nearest_hit(const Vec<3>& from, const Vec<3>& to,
                                 const std::function<bool(std::size_t)>& accept) const {
  const K::Segment_3 seg(pt(from), pt(to));
  if (!impl_->tree.do_intersect(seg)) return std::numeric_limits<double>::infinity();
  std::vector<Tree::Intersection_and_primitive_id<K::Segment_3>::Type> hits;
  impl_->tree.all_intersections(seg, std::back_inserter(hits));
  double best = std::numeric_limits<double>::infinity();
  for (const auto& h : hits) {
    if (accept && !accept(static_cast<std::size_t>(h.second.idx()))) continue;
    if (const auto* p = boost::get<K::Point_3>(&h.first)) {
      best = std::min(best, CGAL::to_double(CGAL::squared_distance(pt(from), *p)));
    } else if (const auto* s2 = boost::get<K::Segment_3>(&h.first)) {
      best = std::min({best, CGAL::to_double(CGAL::squared_distance(pt(from), s2->source())),
                       CGAL::to_double(CGAL::squared_distance(pt(from), s2->target()))});
    }
  }
  return std::sqrt(best);
}

std::size_t SurfaceIndex::nearest_triangle(const Vec<3>& p) const {
  const auto r = impl_->tree.closest_point_and_primitive(pt(p));
  return static_cast<std::size_t>(r.second.idx());
}

Box<3> SurfaceIndex::bbox() const {
  const auto b = impl_->tree.bbox();
  return {{b.xmin(), b.ymin(), b.zmin()}, {b.xmax(), b.ymax(), b.zmax()}};
}

}  // namespace treemesh::mesh
