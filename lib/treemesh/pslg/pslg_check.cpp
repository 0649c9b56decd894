// Validation of a PSLG (pslg_check.h): the checks Triangle leaves to luck (it merges duplicate
// vertices with a warning and inserts crossing segments' intersection points with -p), done
// exactly and reported with file and line. Candidate pairs (segment-segment, vertex-segment,
// seed-segment) come from CGAL's box_intersection_d (Zomorodian & Edelsbrunner's streamed
// segment tree, a sort-and-sweep below its cutoff) on the segments' bounding boxes, long segments
// cut into pieces first; only candidates are tested with the exact orientation predicate.
// Unlike a uniform grid, this stays near-linear when the detail is clustered (a 100k-point
// airfoil inside a far-field box put all segments into two cells of a 100k-cell grid).

#include "treemesh/pslg/pslg_check.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "treemesh/core/error.h"

namespace treemesh::mesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

// ---------------------------------------------------------------------------------------------
// Message helpers

std::string fmt(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string fmt(const Vec<2>& x) {
  // Appended piece by piece: "(" + std::string temporaries trips GCC 12's -Wrestrict.
  std::string s = "(";
  s += fmt(x[0]);
  s += ", ";
  s += fmt(x[1]);
  s += ")";
  return s;
}

std::size_t line_of(const std::vector<std::size_t>& lines, std::size_t i) {
  return i < lines.size() ? lines[i] : 0;
}

/// Names elements the way the user numbered them, and locates them.
class Namer {
 public:
  explicit Namer(const Pslg& p) : p_(p), base_(p.source.empty() ? 1 : p.first_index) {}

  std::string vertex(std::size_t i) const { return "vertex " + number(i); }
  std::string segment(std::size_t i) const { return "segment " + number(i); }
  std::string hole(std::size_t i) const { return "hole " + number(i); }
  std::string region(std::size_t i) const { return "region " + number(i); }
  std::string number(std::size_t i) const {
    return std::to_string(static_cast<long long>(i) + base_);
  }
  int base() const { return base_; }

  /// "FILE:LINE: ", "FILE: " or "" (nothing known).
  std::string where(std::size_t line) const {
    std::string s = p_.source;
    if (line > 0) s += (s.empty() ? "line " : ":") + std::to_string(line);
    return s.empty() ? s : s + ": ";
  }
  /// " (line N)" for a second element, or "".
  static std::string also(std::size_t line) {
    return line > 0 ? " (line " + std::to_string(line) + ")" : "";
  }

  std::size_t vline(std::size_t i) const { return line_of(p_.vertex_line, i); }
  std::size_t sline(std::size_t i) const { return line_of(p_.segment_line, i); }

 private:
  const Pslg& p_;
  int base_;
};

// ---------------------------------------------------------------------------------------------
// Candidate pairs: boxes around pieces of segments, intersected with CGAL's box_intersection_d

/// What a box stands for: a piece of segment `index`, or vertex/seed `index` (a point box).
struct BoxInfo {
  std::uint32_t index;
  bool point;
};
using SegBox = CGAL::Box_intersection_d::Box_with_info_d<double, 2, BoxInfo>;

SegBox point_box(const Vec<2>& x, std::uint32_t index) {
  double lo[2] = {x[0], x[1]}, hi[2] = {x[0], x[1]};
  return SegBox(lo, hi, BoxInfo{index, true});
}

/// Closed boxes covering every segment. A segment much longer than the average is cut into
/// pieces of about twice the average length, each boxed separately (padded by far more than the
/// rounding of the cut points), so that a long diagonal does not become a candidate against every
/// short segment under its bounding box. At most about 1.5 boxes per segment.
std::vector<SegBox> segment_boxes(const Pslg& p) {
  const std::size_t ns = p.segments.size();
  std::vector<double> length(ns);
  double total = 0;
  for (std::size_t i = 0; i < ns; ++i) {
    const Vec<2>& a = p.vertices[p.segments[i][0]];
    const Vec<2>& b = p.vertices[p.segments[i][1]];
    length[i] = std::hypot(b[0] - a[0], b[1] - a[1]);
    total += length[i];
  }
  const double piece = ns > 0 ? 2 * total / static_cast<double>(ns) : 0;
  std::vector<SegBox> boxes;
  boxes.reserve(ns + ns / 2 + 1);
  for (std::size_t i = 0; i < ns; ++i) {
    const Vec<2>& a = p.vertices[p.segments[i][0]];
    const Vec<2>& b = p.vertices[p.segments[i][1]];
    const BoxInfo info{static_cast<std::uint32_t>(i), false};
    const double m = piece > 0 && std::isfinite(length[i]) ? std::ceil(length[i] / piece) : 1;
    if (!(m > 1)) {
      double lo[2], hi[2];
      for (int ax = 0; ax < 2; ++ax) {
        lo[ax] = std::min(a[ax], b[ax]);
        hi[ax] = std::max(a[ax], b[ax]);
      }
      boxes.emplace_back(lo, hi, info);
      continue;
    }
    const auto pieces = static_cast<std::size_t>(m);
    double pad[2];
    for (int ax = 0; ax < 2; ++ax)
      pad[ax] = 1e-14 * std::max(std::abs(a[ax]), std::abs(b[ax])) +
                std::numeric_limits<double>::min();
    const auto at = [&](std::size_t k, int ax) {
      if (k == 0) return a[ax];
      if (k == pieces) return b[ax];
      return a[ax] + (b[ax] - a[ax]) * (static_cast<double>(k) / m);
    };
    for (std::size_t k = 0; k < pieces; ++k) {
      double lo[2], hi[2];
      for (int ax = 0; ax < 2; ++ax) {
        lo[ax] = std::min(at(k, ax), at(k + 1, ax)) - pad[ax];
        hi[ax] = std::max(at(k, ax), at(k + 1, ax)) + pad[ax];
      }
      boxes.emplace_back(lo, hi, info);
    }
  }
  return boxes;
}

/// Calls f(point index, segment index) for every point whose box meets a box of the segment.
template <class F>
void points_near_segments(const std::vector<Vec<2>>& points, std::vector<SegBox> segment_boxes,
                          F&& f) {
  std::vector<SegBox> boxes;
  boxes.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    boxes.push_back(point_box(points[i], static_cast<std::uint32_t>(i)));
  CGAL::box_intersection_d(boxes.begin(), boxes.end(), segment_boxes.begin(),
                           segment_boxes.end(), [&](const SegBox& x, const SegBox& y) {
                             const bool x_is_point = x.info().point;
                             f((x_is_point ? x : y).info().index,
                               (x_is_point ? y : x).info().index);
                           });
}

// ---------------------------------------------------------------------------------------------
// Exact geometry

Point pt(const Vec<2>& x) { return Point(x[0], x[1]); }

/// True when x lies strictly inside segment a-b (collinear and strictly between).
bool in_interior(const Point& x, const Point& a, const Point& b) {
  return CGAL::orientation(a, b, x) == CGAL::COLLINEAR &&
         CGAL::collinear_are_strictly_ordered_along_line(a, x, b);
}

/// True when x lies on the closed segment a-b.
bool on_closed(const Point& x, const Point& a, const Point& b) {
  return CGAL::orientation(a, b, x) == CGAL::COLLINEAR &&
         CGAL::collinear_are_ordered_along_line(a, x, b);
}

/// How two segments (without duplicate vertices, zero lengths or duplicate segments) meet.
/// A T-junction (an endpoint of one in the interior of the other) is left to the vertex pass.
struct Contact {
  enum Kind { kNone, kOverlap, kCross } kind = kNone;
  Vec<2> from{}, to{};  // overlap piece, or the crossing point in `from`
};

Contact contact(const Pslg& p, const std::array<std::uint32_t, 2>& s,
                const std::array<std::uint32_t, 2>& t) {
  const Vec<2>*v[4] = {&p.vertices[s[0]], &p.vertices[s[1]], &p.vertices[t[0]],
                       &p.vertices[t[1]]};
  const Point a = pt(*v[0]), b = pt(*v[1]), c = pt(*v[2]), d = pt(*v[3]);
  Contact out;

  // One shared endpoint x: they overlap when the other two endpoints lie on the same ray from x.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      if (s[i] != t[j]) continue;
      const Point& x = i == 0 ? a : b;
      const Point& u = i == 0 ? b : a;
      const Point& w = j == 0 ? d : c;
      if (CGAL::orientation(x, u, w) != CGAL::COLLINEAR) return out;
      if (CGAL::collinear_are_ordered_along_line(x, w, u)) {
        out = {Contact::kOverlap, *v[i], *v[2 + (1 - j)]};
      } else if (CGAL::collinear_are_ordered_along_line(x, u, w)) {
        out = {Contact::kOverlap, *v[i], *v[1 - i]};
      }
      return out;
    }

  const auto o1 = CGAL::orientation(a, b, c), o2 = CGAL::orientation(a, b, d);
  if (o1 == CGAL::COLLINEAR && o2 == CGAL::COLLINEAR) {
    // Collinear: an overlap when some endpoint is strictly inside the other segment; the
    // overlap piece is the middle two of the four endpoints in order along the line.
    if (!(CGAL::collinear_are_strictly_ordered_along_line(a, c, b) ||
          CGAL::collinear_are_strictly_ordered_along_line(a, d, b) ||
          CGAL::collinear_are_strictly_ordered_along_line(c, a, d) ||
          CGAL::collinear_are_strictly_ordered_along_line(c, b, d)))
      return out;
    std::array<int, 4> order = {0, 1, 2, 3};
    const Point pts[4] = {a, b, c, d};
    std::sort(order.begin(), order.end(), [&](int i, int j) {
      return CGAL::compare_xy(pts[i], pts[j]) == CGAL::SMALLER;
    });
    out = {Contact::kOverlap, *v[order[1]], *v[order[2]]};
    return out;
  }
  if (o1 == CGAL::COLLINEAR || o2 == CGAL::COLLINEAR || o1 == o2) return out;
  const auto o3 = CGAL::orientation(c, d, a), o4 = CGAL::orientation(c, d, b);
  if (o3 == CGAL::COLLINEAR || o4 == CGAL::COLLINEAR || o3 == o4) return out;
  // A proper crossing; the point itself is only for the message.
  const double ex = (*v[1])[0] - (*v[0])[0], ey = (*v[1])[1] - (*v[0])[1];
  const double fx = (*v[3])[0] - (*v[2])[0], fy = (*v[3])[1] - (*v[2])[1];
  const double gx = (*v[2])[0] - (*v[0])[0], gy = (*v[2])[1] - (*v[0])[1];
  const double tpar = (gx * fy - gy * fx) / (ex * fy - ey * fx);
  out.kind = Contact::kCross;
  out.from = {(*v[0])[0] + tpar * ex, (*v[0])[1] + tpar * ey};
  return out;
}

/// Keeps the defect with the smallest key (the one appearing earliest in the file).
template <class Key>
struct Earliest {
  std::optional<Key> key;
  void offer(const Key& k) {
    if (!key || k < *key) key = k;
  }
};

// ---------------------------------------------------------------------------------------------
// The checks, in the order they are reported

class Checker {
 public:
  explicit Checker(const Pslg& p) : p_(p), n_(p) {}

  void run() {
    check_vertices();
    check_segment_references();
    check_zero_length();
    check_duplicate_vertices();
    check_duplicate_segments();
    const std::vector<SegBox> boxes = segment_boxes(p_);
    check_segment_pairs(boxes);
    check_vertices_on_segments(boxes);
    check_seeds(boxes);
  }

 private:
  [[noreturn]] void fail(const std::string& msg) const { throw InputError(msg); }

  void check_vertices() {
    if (p_.vertices.empty()) fail(n_.where(0) + "the PSLG has no vertices");
    for (std::size_t i = 0; i < p_.vertices.size(); ++i)
      if (!treemesh::is_finite<2>(p_.vertices[i]))
        fail(n_.where(n_.vline(i)) + n_.vertex(i) + " has a non-finite coordinate " +
             fmt(p_.vertices[i]));
    bbox_.lo = bbox_.hi = p_.vertices[0];
    for (const auto& x : p_.vertices)
      for (int a = 0; a < 2; ++a) {
        bbox_.lo[a] = std::min(bbox_.lo[a], x[a]);
        bbox_.hi[a] = std::max(bbox_.hi[a], x[a]);
      }
  }

  void check_segment_references() const {
    const std::size_t nv = p_.vertices.size();
    for (std::size_t i = 0; i < p_.segments.size(); ++i)
      for (const std::uint32_t v : p_.segments[i])
        if (v >= nv)
          fail(n_.where(n_.sline(i)) + n_.segment(i) + " references vertex " + n_.number(v) +
               ", which does not exist (vertices are numbered " + n_.number(0) + ".." +
               n_.number(nv - 1) + ")");
  }

  void check_zero_length() const {
    for (std::size_t i = 0; i < p_.segments.size(); ++i) {
      const auto [a, b] = p_.segments[i];
      if (a == b)
        fail(n_.where(n_.sline(i)) + n_.segment(i) + " has zero length: both endpoints are " +
             n_.vertex(a));
      if (p_.vertices[a] == p_.vertices[b])
        fail(n_.where(n_.sline(i)) + n_.segment(i) + " has zero length: its endpoints " +
             n_.vertex(a) + Namer::also(n_.vline(a)) + " and " + n_.vertex(b) +
             Namer::also(n_.vline(b)) + " are both at " + fmt(p_.vertices[a]));
    }
  }

  void check_duplicate_vertices() const {
    std::vector<std::uint32_t> order(p_.vertices.size());
    std::iota(order.begin(), order.end(), 0u);
    const auto& v = p_.vertices;
    std::sort(order.begin(), order.end(), [&](std::uint32_t i, std::uint32_t j) {
      return std::tie(v[i][0], v[i][1], i) < std::tie(v[j][0], v[j][1], j);
    });
    Earliest<std::pair<std::uint32_t, std::uint32_t>> dup;  // (later, earlier)
    for (std::size_t k = 1, first = 0; k < order.size(); ++k) {
      if (v[order[k]] != v[order[first]]) {
        first = k;
        continue;
      }
      dup.offer({order[k], order[first]});
    }
    if (!dup.key) return;
    const auto [j, i] = *dup.key;
    fail(n_.where(n_.vline(i)) + n_.vertex(i) + " is duplicated by " + n_.vertex(j) +
         Namer::also(n_.vline(j)) + ": both are at " + fmt(v[i]));
  }

  void check_duplicate_segments() const {
    std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> keys;
    keys.reserve(p_.segments.size());
    for (std::size_t i = 0; i < p_.segments.size(); ++i) {
      const auto [a, b] = p_.segments[i];
      keys.emplace_back(std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(i));
    }
    std::sort(keys.begin(), keys.end());
    Earliest<std::pair<std::uint32_t, std::uint32_t>> dup;  // (later, earlier)
    for (std::size_t k = 1, first = 0; k < keys.size(); ++k) {
      if (std::get<0>(keys[k]) != std::get<0>(keys[first]) ||
          std::get<1>(keys[k]) != std::get<1>(keys[first])) {
        first = k;
        continue;
      }
      dup.offer({std::get<2>(keys[k]), std::get<2>(keys[first])});
    }
    if (!dup.key) return;
    const auto [j, i] = *dup.key;
    const auto [a, b] = p_.segments[i];
    fail(n_.where(n_.sline(i)) + n_.segment(i) + " is duplicated by " + n_.segment(j) +
         Namer::also(n_.sline(j)) + ": both join " + n_.vertex(a) + " and " + n_.vertex(b));
  }

  void check_segment_pairs(const std::vector<SegBox>& boxes) const {
    struct Found {
      std::pair<std::uint32_t, std::uint32_t> key;  // (later, earlier) segment
      Contact contact;
    };
    std::optional<Found> first[3];  // by Contact::Kind
    // A pair may be reported once per pair of their pieces' boxes; the outcome is the same.
    std::vector<SegBox> work(boxes);
    CGAL::box_self_intersection_d(work.begin(), work.end(), [&](const SegBox& x, const SegBox& y) {
      std::uint32_t s = x.info().index, t = y.info().index;
      if (s == t) return;  // two pieces of one segment
      if (s > t) std::swap(s, t);
      const Contact k = contact(p_, p_.segments[s], p_.segments[t]);
      if (k.kind == Contact::kNone) return;
      auto& slot = first[k.kind];
      const std::pair<std::uint32_t, std::uint32_t> key{t, s};
      if (!slot || key < slot->key) slot = Found{key, k};
    });
    if (const auto& f = first[Contact::kOverlap]) {
      const auto [t, s] = f->key;
      fail(n_.where(n_.sline(s)) + n_.segment(s) + " overlaps " + n_.segment(t) +
           Namer::also(n_.sline(t)) + " from " + fmt(f->contact.from) + " to " +
           fmt(f->contact.to));
    }
    if (const auto& f = first[Contact::kCross]) {
      const auto [t, s] = f->key;
      fail(n_.where(n_.sline(s)) + n_.segment(s) + " crosses " + n_.segment(t) +
           Namer::also(n_.sline(t)) + " at " + fmt(f->contact.from));
    }
  }

  void check_vertices_on_segments(const std::vector<SegBox>& boxes) const {
    Earliest<std::pair<std::uint32_t, std::uint32_t>> on;  // (segment, vertex)
    points_near_segments(p_.vertices, boxes, [&](std::uint32_t v, std::uint32_t s) {
      const auto [a, b] = p_.segments[s];
      if (a == v || b == v) return;
      if (in_interior(pt(p_.vertices[v]), pt(p_.vertices[a]), pt(p_.vertices[b])))
        on.offer({s, v});
    });
    if (!on.key) return;
    const auto [s, v] = *on.key;
    fail(n_.where(n_.vline(v)) + n_.vertex(v) + " lies on " + n_.segment(s) +
         Namer::also(n_.sline(s)) + " at " + fmt(p_.vertices[v]) +
         " without being one of its endpoints");
  }

  /// Hole and region seeds, holes first: finite, inside the vertices' bounding box (and region
  /// values finite); then on no segment, endpoints included.
  void check_seeds(const std::vector<SegBox>& boxes) const {
    const std::size_t nh = p_.holes.size(), n = nh + p_.regions.size();
    const auto point = [&](std::size_t i) -> const Vec<2>& {
      return i < nh ? p_.holes[i] : p_.regions[i - nh].point;
    };
    const auto name = [&](std::size_t i) { return i < nh ? n_.hole(i) : n_.region(i - nh); };
    const auto where = [&](std::size_t i) {
      return n_.where(i < nh ? line_of(p_.hole_line, i) : line_of(p_.region_line, i - nh));
    };

    std::vector<Vec<2>> seeds(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec<2>& x = seeds[i] = point(i);
      if (!treemesh::is_finite<2>(x))
        fail(where(i) + name(i) + " has a non-finite coordinate " + fmt(x));
      if (!bbox_.contains(x))
        fail(where(i) + name(i) + " at " + fmt(x) +
             " lies outside the bounding box of the vertices, " + fmt(bbox_.lo) + " to " +
             fmt(bbox_.hi));
      if (i < nh) continue;
      const auto& r = p_.regions[i - nh];
      if (!std::isfinite(r.attribute))
        fail(where(i) + name(i) + " has a non-finite attribute " + fmt(r.attribute));
      if (std::isnan(r.max_area)) fail(where(i) + name(i) + " has a NaN maximum area");
    }

    std::vector<std::optional<std::uint32_t>> hit(n);  // the smallest segment it lies on
    points_near_segments(seeds, boxes, [&](std::uint32_t i, std::uint32_t s) {
      const auto [a, b] = p_.segments[s];
      if ((!hit[i] || s < *hit[i]) &&
          on_closed(pt(seeds[i]), pt(p_.vertices[a]), pt(p_.vertices[b])))
        hit[i] = s;
    });
    for (std::size_t i = 0; i < n; ++i)
      if (hit[i])
        fail(where(i) + name(i) + " at " + fmt(seeds[i]) + " lies on " + n_.segment(*hit[i]) +
             Namer::also(n_.sline(*hit[i])));
  }

  const Pslg& p_;
  Namer n_;
  Box<2> bbox_;
};

}  // namespace

void check_pslg(const Pslg& p) { Checker(p).run(); }

}  // namespace treemesh::mesh
