// The domain of a PSLG by Triangle's rules (see input_domain.h): CGAL constrained Delaunay
// triangulation of the input, flood fill of exterior, holes and regions across unconstrained
// edges, point location for queries.
#include "treemesh/pslg/input_domain.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <cmath>
#include <vector>

#include "treemesh/core/error.h"

namespace treemesh::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int state = 0;  // 0 unvisited, 1 domain, 2 exterior, 3 hole
  int region = 0;
  double max_area = -1;
  bool region_set = false;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

template <class F>
void flood(CDT&, CDT::Face_handle start, F&& visit) {
  std::vector<CDT::Face_handle> stack{start};
  while (!stack.empty()) {
    auto f = stack.back();
    stack.pop_back();
    if (!visit(f)) continue;
    for (int i = 0; i < 3; ++i)
      if (!f->is_constrained(i)) stack.push_back(f->neighbor(i));
  }
}

}  // namespace

struct InputDomain::Impl {
  CDT cdt;
  mutable CDT::Face_handle hint;
};

InputDomain::~InputDomain() = default;
InputDomain::InputDomain(InputDomain&&) noexcept = default;

InputDomain::InputDomain(const Pslg& p, bool convex_hull) : impl_(std::make_unique<Impl>()) {
  CDT& cdt = impl_->cdt;
  std::vector<CDT::Vertex_handle> vh;
  vh.reserve(p.vertices.size());
  for (const auto& v : p.vertices) vh.push_back(cdt.insert(K::Point_2(v[0], v[1])));
  for (const auto& s : p.segments)
    if (vh[s[0]] != vh[s[1]]) cdt.insert_constraint(vh[s[0]], vh[s[1]]);

  // Exterior: from the infinite faces (which are never part of the domain).
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
    if (!cdt.is_infinite(f)) continue;
    f->info().state = 2;
    if (convex_hull) continue;
    for (int i = 0; i < 3; ++i) {
      auto g = f->neighbor(i);
      if (cdt.is_infinite(g) || f->is_constrained(i)) continue;
      flood(cdt, g, [&](CDT::Face_handle h) {
        if (cdt.is_infinite(h) || h->info().state != 0) return false;
        h->info().state = 2;
        return true;
      });
    }
  }
  for (const auto& hole : p.holes) {
    auto f = cdt.locate(K::Point_2(hole[0], hole[1]));
    if (f == nullptr || cdt.is_infinite(f)) continue;
    flood(cdt, f, [&](CDT::Face_handle h) {
      if (cdt.is_infinite(h) || h->info().state == 3 || h->info().state == 2) return false;
      h->info().state = 3;
      return true;
    });
  }
  // Region ids: the attributes when all are integers, else 1, 2, ... in file order.
  bool integer_attributes = true;
  for (const auto& r : p.regions)
    integer_attributes = integer_attributes && std::isfinite(r.attribute) &&
                         std::floor(r.attribute) == r.attribute && std::abs(r.attribute) < 0x1p31;
  int region_number = 0;
  for (const auto& r : p.regions) {
    ++region_number;
    const int id = integer_attributes ? static_cast<int>(r.attribute) : region_number;
    auto f = cdt.locate(K::Point_2(r.point[0], r.point[1]));
    if (f == nullptr || cdt.is_infinite(f)) continue;
    if (r.max_area > 0) has_area_bounds_ = true;
    flood(cdt, f, [&](CDT::Face_handle h) {
      if (cdt.is_infinite(h) || h->info().region_set) return false;
      h->info().region_set = true;
      h->info().region = id;
      h->info().max_area = r.max_area;
      return true;
    });
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().state == 0) {
      f->info().state = 1;
      const auto& a = f->vertex(0)->point();
      const auto& b = f->vertex(1)->point();
      const auto& c = f->vertex(2)->point();
      area_ += std::abs(CGAL::area(a, b, c));
    }
  }
  if (!(area_ > 0))
    throw InputError((p.source.empty() ? std::string("input") : p.source) +
                     ": the segments enclose no region (the whole convex hull is exterior or "
                     "holes); close the boundary or set convex_hull");
}

Pslg close_with_convex_hull(const Pslg& p) {
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh;
  vh.reserve(p.vertices.size());
  for (const auto& v : p.vertices) {
    vh.push_back(cdt.insert(K::Point_2(v[0], v[1])));
    vh.back()->info() = static_cast<std::uint32_t>(vh.size() - 1);
  }
  for (const auto& s : p.segments)
    if (vh[s[0]] != vh[s[1]]) cdt.insert_constraint(vh[s[0]], vh[s[1]]);
  Pslg out = p;
  // Hull edges: the finite edges of infinite faces; those that are no segment are added.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
    if (!cdt.is_infinite(f)) continue;
    const int inf = f->index(cdt.infinite_vertex());
    if (f->is_constrained(inf)) continue;
    const auto a = f->vertex(CDT::ccw(inf)), b = f->vertex(CDT::cw(inf));
    out.segments.push_back({a->info(), b->info()});
    out.segment_markers.resize(out.segments.size() - 1, 0);
    out.segment_markers.push_back(1);
    if (!out.segment_line.empty()) out.segment_line.push_back(0);
  }
  return out;
}

DomainPoint InputDomain::classify(const Vec<2>& q) const {
  const CDT& cdt = impl_->cdt;
  auto f = cdt.locate(K::Point_2(q[0], q[1]), impl_->hint);
  DomainPoint d;
  if (f == nullptr || cdt.is_infinite(f)) return d;
  impl_->hint = f;
  d.inside = f->info().state == 1;
  d.region = f->info().region;
  d.max_area = f->info().max_area;
  return d;
}

}  // namespace treemesh::mesh
