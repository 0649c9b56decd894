// Nearest points on one boundary group (group_index.h).
#include "treemesh/surface/group_index.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <vector>

namespace treemesh::mesh {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
K::Point_3 pt(const Vec<3>& p) { return {p[0], p[1], p[2]}; }

Vec<3> sub(const Vec<3>& a, const Vec<3>& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec<3>& a, const Vec<3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec<3> along(const Vec<3>& a, const Vec<3>& d, double t) {
  return {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]};
}
}  // namespace

struct GroupIndex::Tree {
  std::vector<Triangle> triangles;
  std::vector<std::size_t> ids;  // into the surface's triangles
  AabbTree tree;
};

GroupIndex::GroupIndex(const TriangleSurface& s)
    : s_(s), tags_(s.triangle_tag.begin(), s.triangle_tag.end()) {
  // Triangles past the end of triangle_tag (all of them when it is empty) have tag 0.
  if (s.triangle_tag.size() < s.triangles.size()) tags_.push_back(0);
  std::sort(tags_.begin(), tags_.end());
  tags_.erase(std::unique(tags_.begin(), tags_.end()), tags_.end());
}
GroupIndex::~GroupIndex() = default;

bool GroupIndex::has(int tag) const { return std::binary_search(tags_.begin(), tags_.end(), tag); }

void GroupIndex::build_trees() const {
  for (int tag : tags_) tree(tag);
}

const GroupIndex::Tree* GroupIndex::tree(int tag) const {
  // A built tree is found without changing the map (concurrent queries after build_trees()).
  if (const auto it = trees_.find(tag); it != trees_.end()) return it->second.get();
  auto& slot = trees_[tag];
  if (!slot && !has(tag)) {  // no such group: nothing to be near
    trees_.erase(tag);
    return nullptr;
  }
  if (!slot) {
    slot = std::make_unique<Tree>();
    for (std::size_t t = 0; t < s_.triangles.size(); ++t) {
      if ((t < s_.triangle_tag.size() ? s_.triangle_tag[t] : 0) != tag) continue;
      const auto& c = s_.triangles[t];
      slot->triangles.emplace_back(pt(s_.vertices[c[0]]), pt(s_.vertices[c[1]]),
                                   pt(s_.vertices[c[2]]));
      slot->ids.push_back(t);
    }
    slot->tree.insert(slot->triangles.cbegin(), slot->triangles.cend());
    slot->tree.build();
    slot->tree.accelerate_distance_queries();
  }
  return slot.get();
}

bool GroupIndex::within(int tag, const Vec<3>& p, double tol) const {
  const Tree* tr = tree(tag);
  if (!tr) return false;
  const CGAL::Bbox_3 box(p[0] - tol, p[1] - tol, p[2] - tol, p[0] + tol, p[1] + tol, p[2] + tol);
  std::vector<Iterator> hits;
  tr->tree.all_intersected_primitives(box, std::back_inserter(hits));
  for (const auto& it : hits) {
    const auto& c = s_.triangles[tr->ids[static_cast<std::size_t>(it - tr->triangles.cbegin())]];
    const Vec<3> q =
        closest_on_triangle(p, s_.vertices[c[0]], s_.vertices[c[1]], s_.vertices[c[2]]);
    if (dot(sub(q, p), sub(q, p)) <= tol * tol) return true;
  }
  return false;
}

Vec<3> GroupIndex::closest(int tag, const Vec<3>& p, double* squared_distance,
                           std::size_t* triangle) const {
  return closest_near(tag, p, s_.triangles.size(), squared_distance, triangle);
}

Vec<3> GroupIndex::closest_near(int tag, const Vec<3>& p, std::size_t hint,
                                double* squared_distance, std::size_t* triangle) const {
  const Tree* slot = tree(tag);
  if (!slot) {
    if (squared_distance) *squared_distance = 1e300;
    return p;
  }
  const auto local = std::lower_bound(slot->ids.begin(), slot->ids.end(), hint);
  std::pair<K::Point_3, Iterator> hit;
  if (local != slot->ids.end() && *local == hint) {
    const auto it = slot->triangles.cbegin() + (local - slot->ids.begin());
    const auto& c = s_.triangles[hint];
    hit = slot->tree.closest_point_and_primitive(
        pt(p),
        {pt(closest_on_triangle(p, s_.vertices[c[0]], s_.vertices[c[1]], s_.vertices[c[2]])), it});
  } else {
    hit = slot->tree.closest_point_and_primitive(pt(p));
  }
  const std::size_t t = slot->ids[static_cast<std::size_t>(hit.second - slot->triangles.cbegin())];
  const auto& c = s_.triangles[t];
  const Vec<3> q = closest_on_triangle(p, s_.vertices[c[0]], s_.vertices[c[1]], s_.vertices[c[2]]);
  if (squared_distance) *squared_distance = dot(sub(q, p), sub(q, p));
  if (triangle) *triangle = t;
  return q;
}

Vec<3> closest_on_segment(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b, double* t_out) {
  const Vec<3> d = sub(b, a);
  const double dd = dot(d, d);
  double t = dd > 0 ? dot(sub(p, a), d) / dd : 0;
  t = std::clamp(t, 0.0, 1.0);
  if (t_out) *t_out = t;
  if (t == 0) return a;
  if (t == 1) return b;
  return along(a, d, t);
}

Vec<3> closest_on_triangle(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi region of p decides.
  const Vec<3> ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec<3> bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return along(a, ab, d1 / (d1 - d3));
  const Vec<3> cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return along(a, ac, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return along(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w};
}

}  // namespace treemesh::mesh
