// Splitting curve chords that leave the input curve (curve_chords.h).
#include "treemesh/mesh3d/curve_chords.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <tuple>
#include <vector>

#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/mesh3d/polyline.h"
#include "treemesh/surface/group_index.h"

namespace treemesh::mesh {

namespace {

using detail::Polyline;

double dist2(const Vec<3>& a, const Vec<3>& b) { return Polyline::d2(a, b); }

double signed_volume(const std::array<Vec<3>, 4>& p) {
  Vec<3> u, v, w;
  for (int k = 0; k < 3; ++k)
    u[k] = p[1][k] - p[0][k], v[k] = p[2][k] - p[0][k], w[k] = p[3][k] - p[0][k];
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/// Smallest and largest dihedral angle of a tet (degrees); false when it is not positive.
bool extremes(const std::array<Vec<3>, 4>& p, double& lo, double& hi) {
  if (!(signed_volume(p) > 0)) return false;
  std::tie(lo, hi) = dihedral_extremes(p[0], p[1], p[2], p[3]);
  return std::isfinite(lo) && std::isfinite(hi);
}

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

class ChordSplitter {
 public:
  ChordSplitter(TetMesh& m, FeatureConstraints& fc, std::vector<std::uint32_t>& moved,
                const CurveChordParams& p, CurveChordStats& st)
      : m_(m), fc_(fc), moved_(moved), p_(p), st_(st) {}

  void run() {
    if (!(p_.tolerance > 0) || m_.boundary.empty()) return;
    std::vector<double> len;
    Vec<3> lo = m_.vertices[m_.boundary[0][0]], hi = lo;
    for (const auto& f : m_.boundary)
      for (int k = 0; k < 3; ++k) {
        const auto a = f[k], b = f[(k + 1) % 3];
        if (a < b) len.push_back(std::sqrt(dist2(m_.vertices[a], m_.vertices[b])));
        for (int d = 0; d < 3; ++d)
          lo[d] = std::min(lo[d], m_.vertices[a][d]), hi[d] = std::max(hi[d], m_.vertices[a][d]);
      }
    if (len.empty()) return;
    std::nth_element(len.begin(), len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2),
                     len.end());
    tol_ = p_.tolerance * len[len.size() / 2];
    on_ = 1e-9 * std::sqrt(dist2(lo, hi));
    for (int round = 0; round < 3; ++round)
      if (this->round(round) == 0) break;
  }

 private:
  /// One pass over the boundary edges; returns the splits made.
  std::size_t round(int index) {
    const std::size_t nv = m_.vertices.size();
    // vertex -> tets (this round's; tets a split changes are `touched` and left to the next)
    start_.assign(nv + 1, 0);
    for (const auto& c : m_.cells)
      for (auto v : c) ++start_[v + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    items_.resize(start_.back());
    {
      std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
      for (std::uint32_t t = 0; t < m_.cells.size(); ++t)
        for (auto v : m_.cells[t]) items_[fill[v]++] = t;
    }
    std::vector<std::uint64_t> edges;
    for (const auto& f : m_.boundary)
      for (int k = 0; k < 3; ++k) edges.push_back(edge_key(f[k], f[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<char> touched(nv, 0);
    std::size_t splits = 0;
    for (const auto e : edges) {
      const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e);
      if (touched[a] || touched[b]) continue;
      Vec<3> at;
      int curve = -1;
      if (!split_point(a, b, at, curve, index == 0)) continue;
      // The chord's tets and boundary triangles, found once for both ways to split it.
      const std::vector<std::uint32_t> ring = ring_of(a, b);
      if (ring.empty()) continue;
      const std::vector<std::size_t> faces = faces_on(a, b);
      if (snap(a, b, at, curve, ring, faces, touched) ||
          split(a, b, at, curve, ring, faces, touched))
        ++splits;
    }
    if (std::find(dead_.begin(), dead_.end(), 1) != dead_.end()) {
      std::size_t k = 0;
      for (std::size_t t = 0; t < m_.cells.size(); ++t) {
        if (t < dead_.size() && dead_[t]) continue;
        m_.cells[k] = m_.cells[t];
        if (!m_.cell_region.empty()) m_.cell_region[k] = m_.cell_region[t];
        ++k;
      }
      m_.cells.resize(k);
      if (!m_.cell_region.empty()) m_.cell_region.resize(k);
    }
    dead_.clear();
    return splits;
  }

  /// The tets around edge ab (this round's table).
  std::vector<std::uint32_t> ring_of(std::uint32_t a, std::uint32_t b) const {
    std::vector<std::uint32_t> ring;
    for (std::uint32_t k = start_[a]; k < start_[a + 1]; ++k) {
      const auto& c = m_.cells[items_[k]];
      if (std::find(c.begin(), c.end(), b) != c.end()) ring.push_back(items_[k]);
    }
    return ring;
  }

  /// The windows of sliding a and b, cut so that they stop short of `at`; false when one
  /// cannot be cut (the split is refused).
  bool cut_windows(std::uint32_t a, std::uint32_t b, const Vec<3>& at, int curve,
                   std::vector<std::pair<std::uint32_t, std::vector<Vec<3>>>>& windows) {
    const Polyline& line = polyline(curve);
    const double sp = line.arc_of(at);
    for (auto v : {a, b}) {
      const auto* w = fc_.window(v);
      if (!w) continue;
      double lo, hi;
      if (!span(line, *w, lo, hi)) return false;
      const double s = line.arc_of(m_.vertices[v]);
      if (sp > s)
        hi = std::min(hi, s + 0.4 * (sp - s));
      else
        lo = std::max(lo, s - 0.4 * (s - sp));
      if (!(lo < s && s < hi)) return false;
      windows.emplace_back(v, line.piece(lo, hi));
    }
    return true;
  }

  /// The boundary triangles on edge ab.
  std::vector<std::size_t> faces_on(std::uint32_t a, std::uint32_t b) const {
    std::vector<std::size_t> faces;
    for (std::size_t f = 0; f < m_.boundary.size(); ++f) {
      const auto& g = m_.boundary[f];
      if (std::find(g.begin(), g.end(), a) != g.end() &&
          std::find(g.begin(), g.end(), b) != g.end())
        faces.push_back(f);
    }
    return faces;
  }

  std::uint32_t apex(std::size_t face, std::uint32_t a, std::uint32_t b) const {
    const auto& g = m_.boundary[face];
    return g[0] != a && g[0] != b ? g[0] : g[1] != a && g[1] != b ? g[1] : g[2];
  }

  /// Splits chord ab at `at` with an existing vertex instead of a new one: the apex x of one of
  /// its two boundary triangles, a face vertex nearer to `at` than half the way to a and b
  /// (there a new vertex would make slivers with it, and x left off the curve makes a boundary
  /// triangle with an angle near 180 degrees under the chord). x moves to `at` and joins the
  /// curve (fixed); the tet (a, b, x, .) goes, every other tet around ab becomes two as in
  /// split, the boundary triangle (a, b, x) goes and the other one on ab becomes two. Kept on
  /// the same terms as split, over the ring and x's tets.
  bool snap(std::uint32_t a, std::uint32_t b, const Vec<3>& at, int curve,
            const std::vector<std::uint32_t>& ring, const std::vector<std::size_t>& faces,
            std::vector<char>& touched) {
    if (faces.size() != 2) return false;
    const double reach = 0.25 * std::min(dist2(m_.vertices[a], at), dist2(m_.vertices[b], at));
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t x = apex(faces[side], a, b);
      if (touched[x] || !fc_.is_face_vertex(x) || !(dist2(m_.vertices[x], at) < reach)) continue;
      if (snap_with(a, b, x, at, curve, ring, faces[side], faces[1 - side], touched)) {
        ++st_.snaps;
        return true;
      }
    }
    return false;
  }

  bool snap_with(std::uint32_t a, std::uint32_t b, std::uint32_t x, const Vec<3>& at, int curve,
                 const std::vector<std::uint32_t>& ring, std::size_t gone_face,
                 std::size_t other_face, std::vector<char>& touched) {
    // The tets that change: the ring (split or removed) and x's other tets (x moves).
    std::vector<std::uint32_t> star;
    for (std::uint32_t k = start_[x]; k < start_[x + 1]; ++k)
      if (std::find(ring.begin(), ring.end(), items_[k]) == ring.end()) star.push_back(items_[k]);
    double old_lo = 180, old_hi = 0;
    std::vector<std::uint32_t> changed = ring;
    changed.insert(changed.end(), star.begin(), star.end());
    for (auto t : changed) {
      double lo, hi;
      if (!extremes(corners(m_.cells[t]), lo, hi)) return false;
      old_lo = std::min(old_lo, lo), old_hi = std::max(old_hi, hi);
    }
    const double floor = std::min(p_.min_target, old_lo), cap = std::max(p_.max_target, old_hi);
    const auto ok = [&](const std::array<std::uint32_t, 4>& c) {
      std::array<Vec<3>, 4> q = corners(c);
      for (int k = 0; k < 4; ++k)
        if (c[k] == x) q[k] = at;
      double lo, hi;
      return extremes(q, lo, hi) && lo >= floor && hi <= cap;
    };
    std::size_t with_x = 0;
    for (auto t : ring) {
      const auto& c = m_.cells[t];
      if (std::find(c.begin(), c.end(), x) != c.end()) {
        ++with_x;
        continue;
      }
      for (auto gone : {a, b}) {
        auto d = c;
        std::replace(d.begin(), d.end(), gone, x);
        if (!ok(d)) return refuse();
      }
    }
    if (with_x != 1) return false;  // x is the apex of a boundary triangle on ab: one tet
    for (auto t : star)
      if (!ok(m_.cells[t])) return refuse();
    std::vector<std::pair<std::uint32_t, std::vector<Vec<3>>>> windows;
    if (!cut_windows(a, b, at, curve, windows)) return refuse();
    // Made: x on the curve, the ring's tets split or gone, the boundary triangles.
    m_.vertices[x] = at;
    if (dead_.size() < m_.cells.size()) dead_.resize(m_.cells.size(), 0);
    for (auto t : star)
      for (auto v : m_.cells[t]) touched[v] = 1;
    for (auto t : ring) {
      const auto c = m_.cells[t];  // a copy: split_tet appends to m_.cells
      for (auto v : c) touched[v] = 1;
      if (std::find(c.begin(), c.end(), x) != c.end())
        dead_[t] = 1;
      else
        split_tet(t, a, b, x);
    }
    // The triangle (a, b, x) is gone; its slot takes the second half of the other one.
    m_.boundary[gone_face] = split_face(other_face, a, b, x);
    if (!m_.boundary_marker.empty()) m_.boundary_marker[gone_face] = m_.boundary_marker[other_face];
    fc_.pin_to_curve(x, curve);
    for (auto& [v, w] : windows) fc_.set_window(v, std::move(w));
    const auto it = std::lower_bound(moved_.begin(), moved_.end(), x);
    if (it == moved_.end() || *it != x) moved_.insert(it, x);
    return true;
  }

  bool refuse() {
    ++st_.refused;
    return false;
  }

  /// Where chord (a, b) of a curve is to be split: the curve's own vertex farthest from it,
  /// when that is farther than the tolerance and not near an end.
  bool split_point(std::uint32_t a, std::uint32_t b, Vec<3>& at, int& curve, bool count) {
    const int ca = fc_.curve_of(a), cb = fc_.curve_of(b);
    curve = ca >= 0 ? ca : cb;
    if (curve < 0 || (ca >= 0 && cb >= 0 && ca != cb)) return false;
    const Polyline& line = polyline(curve);
    const Vec<3>&pa = m_.vertices[a], &pb = m_.vertices[b];
    double sa = line.arc_of(pa), sb = line.arc_of(pb);
    // Both ends on the curve (a corner end has no curve of its own).
    if (dist2(line.at(sa), pa) > on_ * on_ || dist2(line.at(sb), pb) > on_ * on_) return false;
    if (sa > sb) std::swap(sa, sb);
    const double chord = std::sqrt(dist2(pa, pb));
    // A loop's piece across its seam, or an edge that skips part of the curve: not a chord.
    if (line.closed() && sb - sa > line.length() / 2) return false;
    if (sb - sa > 3 * chord) return false;
    double worst = 0;
    bool any = false;
    for (std::size_t k = 0; k < line.p.size(); ++k) {
      if (!(line.arc[k] > sa && line.arc[k] < sb)) continue;
      const Vec<3> q = closest_on_segment(line.p[k], pa, pb);
      const double d = std::sqrt(dist2(q, line.p[k]));
      const double f = (line.arc[k] - sa) / (sb - sa);
      if (d > tol_ && f >= p_.min_fraction && f <= 1 - p_.min_fraction && d > worst)
        worst = d, at = line.p[k], any = true;
    }
    if (any && count) ++st_.chords_over;
    return any;
  }

  const Polyline& polyline(int c) {
    const auto i = static_cast<std::size_t>(c);
    if (lines_.size() <= i) lines_.resize(i + 1);
    if (!lines_[i]) lines_[i].emplace(fc_.curve_points(c));
    return *lines_[i];
  }

  /// The piece of `line` a window spans, as arc lengths (a window may run either way: matching
  /// follows a curve in the direction of its path); false for one across a loop's seam.
  static bool span(const Polyline& line, const std::vector<Vec<3>>& w, double& lo, double& hi) {
    lo = line.arc_of(w.front());
    hi = line.arc_of(w.back());
    if (lo > hi) std::swap(lo, hi);
    return lo < hi && (!line.closed() || hi - lo < line.length() / 2);
  }

  bool split(std::uint32_t a, std::uint32_t b, const Vec<3>& at, int curve,
             const std::vector<std::uint32_t>& ring, const std::vector<std::size_t>& faces,
             std::vector<char>& touched) {
    double old_lo = 180, old_hi = 0;
    for (auto t : ring) {
      double lo, hi;
      if (!extremes(corners(m_.cells[t]), lo, hi)) return false;
      old_lo = std::min(old_lo, lo), old_hi = std::max(old_hi, hi);
    }
    const double floor = std::min(p_.min_target, old_lo), cap = std::max(p_.max_target, old_hi);
    for (auto t : ring)
      for (auto gone : {a, b}) {
        auto c = m_.cells[t];
        std::array<Vec<3>, 4> q = corners(c);
        for (int k = 0; k < 4; ++k)
          if (c[k] == gone) q[k] = at;
        double lo, hi;
        if (!extremes(q, lo, hi) || lo < floor || hi > cap) {
          ++st_.refused;
          return false;
        }
      }
    std::vector<std::pair<std::uint32_t, std::vector<Vec<3>>>> windows;
    if (!cut_windows(a, b, at, curve, windows)) return refuse();
    const auto p = static_cast<std::uint32_t>(m_.vertices.size());
    m_.vertices.push_back(at);
    for (auto t : ring) {
      for (auto v : m_.cells[t]) touched[v] = 1;
      split_tet(t, a, b, p);
    }
    touched.push_back(1);
    for (auto f : faces) {
      m_.boundary.push_back(split_face(f, a, b, p));
      if (!m_.boundary_marker.empty()) m_.boundary_marker.push_back(m_.boundary_marker[f]);
    }
    fc_.add_fixed_curve_vertex(p, curve);
    for (auto& [v, w] : windows) fc_.set_window(v, std::move(w));
    moved_.push_back(p);
    ++st_.splits;
    return true;
  }

  /// Tet t around edge ab becomes two at p: t with a -> p, and a new one with b -> p (so both
  /// keep its orientation and region).
  void split_tet(std::uint32_t t, std::uint32_t a, std::uint32_t b, std::uint32_t p) {
    auto c = m_.cells[t], second = c;
    std::replace(c.begin(), c.end(), a, p);
    std::replace(second.begin(), second.end(), b, p);
    m_.cells[t] = c;
    m_.cells.push_back(second);
    if (!dead_.empty()) dead_.push_back(0);
    if (!m_.cell_region.empty()) m_.cell_region.push_back(m_.cell_region[t]);
  }

  /// Boundary triangle f on edge ab becomes f with a -> p; returns the other half (b -> p).
  std::array<std::uint32_t, 3> split_face(std::size_t f, std::uint32_t a, std::uint32_t b,
                                          std::uint32_t p) {
    auto g = m_.boundary[f], second = g;
    std::replace(g.begin(), g.end(), a, p);
    std::replace(second.begin(), second.end(), b, p);
    m_.boundary[f] = g;
    return second;
  }

  std::array<Vec<3>, 4> corners(const std::array<std::uint32_t, 4>& c) const {
    return {m_.vertices[c[0]], m_.vertices[c[1]], m_.vertices[c[2]], m_.vertices[c[3]]};
  }

  TetMesh& m_;
  FeatureConstraints& fc_;
  std::vector<std::uint32_t>& moved_;
  const CurveChordParams& p_;
  CurveChordStats& st_;
  double tol_ = 0, on_ = 0;
  std::vector<std::uint32_t> start_, items_;
  std::vector<char> dead_;  ///< per tet: removed by a snap (this round; compacted at its end)
  std::vector<std::optional<Polyline>> lines_;  // per curve, built on first use
};

}  // namespace

void split_curve_chords(TetMesh& m, FeatureConstraints& fc, std::vector<std::uint32_t>& moved,
                        const CurveChordParams& params, CurveChordStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(params.tolerance >= 0) || !(params.min_fraction >= 0 && params.min_fraction < 0.5))
    throw ParameterError("curve chords: tolerance must be >= 0 and min_fraction in [0, 0.5)");
  CurveChordStats st;
  st.tolerance_used = params.tolerance;
  ChordSplitter(m, fc, moved, params, st).run();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
}

}  // namespace treemesh::mesh
