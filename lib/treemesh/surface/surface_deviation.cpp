// How far the surface in a box is from flat (surface_deviation.h): the triangles meeting the
// box, clipped to it, in smooth pieces; per piece the largest distance from its mean plane.
#include "treemesh/surface/surface_deviation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>

#include "treemesh/surface/detail/plain_triangle_tree.h"

namespace treemesh::mesh {

namespace {
/// A triangle clipped by a box: at most 3 + 6 corners in exact arithmetic; room for round-off
/// near the planes (a clip that would pass the room stops adding corners).
struct Polygon {
  static constexpr int kRoom = 16;
  std::array<Vec<3>, kRoom> p;
  int n = 0;
};

/// Clips a convex polygon to the half-space x[axis] >= v (up = true) or <= v.
void clip(Polygon& poly, int axis, double v, bool up) {
  Polygon out;
  for (int i = 0; i < poly.n; ++i) {
    const Vec<3>& a = poly.p[i];
    const Vec<3>& b = poly.p[(i + 1) % poly.n];
    const double da = up ? a[axis] - v : v - a[axis];
    const double db = up ? b[axis] - v : v - b[axis];
    if (out.n + 2 > Polygon::kRoom) break;
    if (da >= 0) out.p[out.n++] = a;
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      Vec<3> q;
      for (int k = 0; k < 3; ++k) q[k] = a[k] + t * (b[k] - a[k]);
      q[axis] = v;
      out.p[out.n++] = q;
    }
  }
  poly = out;
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}
}  // namespace

struct SurfaceDeviation::Impl {
  detail::PlainTriangles triangles;
  detail::PlainTriangleTree tree;
  std::vector<detail::PlainTriangleTree::Primitive_id> ids;  ///< scratch of deviation_in
};

SurfaceDeviation::~SurfaceDeviation() = default;

SurfaceDeviation::SurfaceDeviation(const TriangleSurface& s, const SurfaceFeatures* features)
    : s_(s), impl_(std::make_unique<Impl>()) {
  const std::size_t n = s.triangles.size();
  impl_->triangles.reserve(n);
  for (const auto& t : s.triangles)
    impl_->triangles.emplace_back(detail::plain_point(s.vertices[t[0]]),
                                  detail::plain_point(s.vertices[t[1]]),
                                  detail::plain_point(s.vertices[t[2]]));
  if (n > 0) {
    impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
    impl_->tree.build();
  }
  across_.assign(n, {-1, -1, -1});
  // Every triangle edge, keyed by its sorted vertex pair; the two of a pair face each other.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> e;  // (key, 3 t + k)
  e.reserve(3 * n);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k)
      e.emplace_back(edge_key(s.triangles[t][k], s.triangles[t][(k + 1) % 3]), 3 * t + k);
  std::sort(e.begin(), e.end());
  std::vector<std::uint64_t> crease;
  if (features) {
    crease.reserve(features->edges.size());
    for (const auto& f : features->edges) crease.push_back(edge_key(f.a, f.b));
    std::sort(crease.begin(), crease.end());
  }
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    if (e[i].first != e[i + 1].first) continue;
    if (i + 2 < e.size() && e[i + 2].first == e[i].first) continue;  // not manifold: no join
    if (i > 0 && e[i - 1].first == e[i].first) continue;
    if (std::binary_search(crease.begin(), crease.end(), e[i].first)) continue;
    const std::uint64_t a = e[i].second, b = e[i + 1].second;
    across_[a / 3][a % 3] = static_cast<std::int64_t>(b / 3);
    across_[b / 3][b % 3] = static_cast<std::int64_t>(a / 3);
  }
}

double SurfaceDeviation::deviation_in(const Box<3>& b) const {
  hit_.clear();
  if (impl_->triangles.empty()) return 0;
  impl_->ids.clear();
  impl_->tree.all_intersected_primitives(detail::plain_box(b), std::back_inserter(impl_->ids));
  for (const auto& id : impl_->ids)
    hit_.push_back(static_cast<std::size_t>(id - impl_->triangles.begin()));
  if (hit_.empty()) return 0;
  std::sort(hit_.begin(), hit_.end());
  const std::size_t k = hit_.size();
  // Smooth pieces: union-find over the hit triangles, joined across non-feature edges.
  parent_.resize(k);
  std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  const auto find = [&](std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  };
  for (std::size_t i = 0; i < k; ++i)
    for (const std::int64_t o : across_[hit_[i]]) {
      if (o < 0) continue;
      const auto it = std::lower_bound(hit_.begin(), hit_.end(), static_cast<std::size_t>(o));
      if (it == hit_.end() || *it != static_cast<std::size_t>(o)) continue;
      const std::size_t a = find(i), c = find(static_cast<std::size_t>(it - hit_.begin()));
      if (a != c) parent_[std::max(a, c)] = std::min(a, c);
    }
  // Each triangle clipped to the box; per piece the area-weighted normal and centroid.
  corners_.clear();
  owner_.clear();
  sums_.assign(k, {0, 0, 0, 0, 0, 0, 0});
  for (std::size_t i = 0; i < k; ++i) {
    const auto& t = s_.triangles[hit_[i]];
    Polygon p;
    p.p[0] = s_.vertices[t[0]], p.p[1] = s_.vertices[t[1]], p.p[2] = s_.vertices[t[2]];
    p.n = 3;
    for (int a = 0; a < 3 && p.n >= 3; ++a) {
      clip(p, a, b.lo[a], true);
      if (p.n >= 3) clip(p, a, b.hi[a], false);
    }
    if (p.n < 3) continue;
    // The polygon's vector area and centroid (a fan from its first corner).
    const std::size_t r = find(i);
    auto& sum = sums_[r];
    for (int j = 1; j + 1 < p.n; ++j) {
      const Vec<3>&o = p.p[0], &q = p.p[j], &w = p.p[j + 1];
      const Vec<3> u{q[0] - o[0], q[1] - o[1], q[2] - o[2]};
      const Vec<3> v{w[0] - o[0], w[1] - o[1], w[2] - o[2]};
      const Vec<3> x{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                     u[0] * v[1] - u[1] * v[0]};
      const double a2 = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      for (int c = 0; c < 3; ++c) {
        sum[c] += x[c];
        sum[3 + c] += a2 * (o[c] + q[c] + w[c]) / 3;
      }
      sum[6] += a2;
    }
    for (int j = 0; j < p.n; ++j) corners_.push_back(p.p[j]), owner_.push_back(r);
  }
  double worst = 0;
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    const auto& sum = sums_[owner_[i]];
    const double len = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
    if (!(sum[6] > 0) || !(len > 0)) continue;
    const Vec<3>& q = corners_[i];
    double d = 0;
    for (int c = 0; c < 3; ++c) d += (q[c] - sum[3 + c] / sum[6]) * sum[c];
    worst = std::max(worst, std::abs(d) / len);
  }
  return worst;
}

}  // namespace treemesh::mesh
