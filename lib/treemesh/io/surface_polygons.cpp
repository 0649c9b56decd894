// Polygon triangulation of the surface readers (surface_parse.h): a fan when convex, else ear
// clipping in the plane of the dominant Newell axis with exact orientation predicates.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io::detail {

using std::string_view;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;

/// The fan from order[0] over the corners c[order[k]].
void fan(const std::uint32_t* c, const std::vector<std::size_t>& order,
         std::vector<Triangle>& out) {
  for (std::size_t k = 1; k + 1 < order.size(); ++k)
    out.push_back({c[order[0]], c[order[k]], c[order[k + 1]]});
}

/// True when the polygon p, whose corners all turn the same way, winds once around: a total
/// turning of 2 pi, not a multiple of it as in a pentagram.
bool winds_once(const std::vector<Point2>& p) {
  const std::size_t n = p.size();
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = p[(i + n - 1) % n];
    const Point2& b = p[i];
    const Point2& c = p[(i + 1) % n];
    const double ux = b.x() - a.x(), uy = b.y() - a.y(), vx = c.x() - b.x(), vy = c.y() - b.y();
    total += std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  }
  return std::abs(std::abs(total) - 2 * std::numbers::pi) < std::numbers::pi;
}

/// Appends the triangles of the polygon with corners c[0..n) to `out`.

}  // namespace

void triangulate(const std::vector<Vec<3>>& vertices, const std::uint32_t* c, std::size_t n,
                 std::vector<Triangle>& out) {
  if (n == 3) {
    out.push_back({c[0], c[1], c[2]});
    return;
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;

  // Newell normal: component `ax` is twice the signed area of the projection along ax.
  double normal[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<3>& a = vertices[c[i]];
    const Vec<3>& b = vertices[c[(i + 1) % n]];
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  int ax = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(normal[a]) > std::abs(normal[ax])) ax = a;
  if (!(std::abs(normal[ax]) > 0)) {  // no area in any projection: nothing better than a fan
    fan(c, order, out);
    return;
  }
  const int u = (ax + 1) % 3, w = (ax + 2) % 3;  // (u, w, ax) is right-handed
  std::vector<Point2> p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(vertices[c[i]][u], vertices[c[i]][w]);
  const CGAL::Orientation turn = normal[ax] > 0 ? CGAL::LEFT_TURN : CGAL::RIGHT_TURN;
  const CGAL::Orientation back = normal[ax] > 0 ? CGAL::RIGHT_TURN : CGAL::LEFT_TURN;

  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i)
    convex = CGAL::orientation(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) == turn;
  if (convex && winds_once(p)) {
    fan(c, order, out);
    return;
  }

  // Ear clipping on a circular list of the remaining corners: corner b is an ear when it turns
  // the polygon's way and no other remaining corner lies in the closed triangle (a, b, d) of it
  // and its neighbours. A cursor walks around the list, starting at the second corner, cutting
  // each ear it meets; a full turn without an ear means the projection crosses itself.
  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  const auto is_ear = [&](std::size_t a, std::size_t b, std::size_t d) {
    if (CGAL::orientation(p[a], p[b], p[d]) != turn) return false;
    for (std::size_t r = next[d]; r != a; r = next[r]) {
      if (c[r] == c[a] || c[r] == c[b] || c[r] == c[d]) continue;  // a corner used twice
      if (CGAL::orientation(p[a], p[b], p[r]) != back &&
          CGAL::orientation(p[b], p[d], p[r]) != back &&
          CGAL::orientation(p[d], p[a], p[r]) != back)
        return false;
    }
    return true;
  };
  std::size_t left = n, cur = 1, misses = 0;
  while (left > 3 && misses < left) {
    const std::size_t a = prev[cur], d = next[cur];
    if (is_ear(a, cur, d)) {
      out.push_back({c[a], c[cur], c[d]});
      next[a] = d;
      prev[d] = a;
      --left;
      misses = 0;
      cur = d;
    } else {
      ++misses;
      cur = d;
    }
  }
  order.clear();
  for (std::size_t k = 0, i = cur; k < left; ++k, i = next[i]) order.push_back(i);
  fan(c, order, out);  // the last triangle, or a fan when no ear was left
}

}  // namespace treemesh::io::detail
