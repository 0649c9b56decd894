// Feature curves closer to each other than a distance (close_features.h): samples along each
// curve, a hash grid of all curves' segments, the pieces around close samples in an AABB tree.
#include "treemesh/surface/close_features.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace treemesh::mesh {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Segments = std::vector<K::Segment_3>;
using Primitive = CGAL::AABB_segment_primitive<K, Segments::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
constexpr double kInf = std::numeric_limits<double>::infinity();

K::Point_3 pt(const Vec<3>& p) { return {p[0], p[1], p[2]}; }
double dist(const Vec<3>& a, const Vec<3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}
Vec<3> mix(const Vec<3>& a, const Vec<3>& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
/// The point of segment a-b nearest to x, and its parameter u in [0, 1].
Vec<3> nearest_on(const Vec<3>& x, const Vec<3>& a, const Vec<3>& b, double& u) {
  double len2 = 0, dot = 0;
  for (int k = 0; k < 3; ++k)
    len2 += (b[k] - a[k]) * (b[k] - a[k]), dot += (x[k] - a[k]) * (b[k] - a[k]);
  u = len2 > 0 ? std::clamp(dot / len2, 0.0, 1.0) : 0;
  return mix(a, b, u);
}

/// One segment of a curve: its ends, the arc length at its start, its curve.
struct Seg {
  Vec<3> a, b;
  double arc;
  std::uint32_t curve;
};
}  // namespace

struct CloseFeatures::Impl {
  Segments pieces;
  std::vector<double> distance;
  Tree tree;
  double closest = kInf;
  Vec<3> closest_at{0, 0, 0};
};

CloseFeatures::~CloseFeatures() = default;

CloseFeatures::CloseFeatures(const TriangleSurface& s, const SurfaceFeatures& f,
                             double max_distance)
    : impl_(std::make_unique<Impl>()) {
  const double D = max_distance;
  // Every curve's segments, and per curve its length, loop flag and end corners.
  std::vector<Seg> segs;
  std::vector<double> length(f.curves.size(), 0);
  for (std::uint32_t c = 0; c < f.curves.size(); ++c) {
    const auto& v = f.curves[c].vertices;
    double arc = 0;
    for (std::size_t k = 1; k < v.size(); ++k) {
      const Vec<3>&a = s.vertices[v[k - 1]], &b = s.vertices[v[k]];
      segs.push_back({a, b, arc, c});
      arc += dist(a, b);
    }
    length[c] = arc;
  }
  if (segs.empty()) return;
  // A hash grid of cell D over the segments' boxes.
  const auto cell = [&](double x) { return static_cast<std::int64_t>(std::floor(x / D)); };
  const auto key = [](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::uint64_t>(i) * 73856093u ^ static_cast<std::uint64_t>(j) * 19349663u ^
           static_cast<std::uint64_t>(k) * 83492791u;
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::uint32_t i = 0; i < segs.size(); ++i) {
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
      lo[a] = cell(std::min(segs[i].a[a], segs[i].b[a])),
      hi[a] = cell(std::max(segs[i].a[a], segs[i].b[a]));
    // Long segments (a CAD model's straight edges) span many cells: their cells along them.
    const double len = dist(segs[i].a, segs[i].b);
    const int steps = std::max(1, static_cast<int>(std::ceil(len / D)));
    std::vector<std::uint64_t> keys;
    for (int t = 0; t <= steps; ++t) {
      const Vec<3> p = mix(segs[i].a, segs[i].b, double(t) / steps);
      const std::int64_t ci = cell(p[0]), cj = cell(p[1]), ck = cell(p[2]);
      for (std::int64_t x = std::max(lo[0], ci - 1); x <= std::min(hi[0], ci + 1); ++x)
        for (std::int64_t y = std::max(lo[1], cj - 1); y <= std::min(hi[1], cj + 1); ++y)
          for (std::int64_t z = std::max(lo[2], ck - 1); z <= std::min(hi[2], ck + 1); ++z)
            keys.push_back(key(x, y, z));
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (auto k : keys) grid[k].push_back(i);
  }
  const auto ends = [&](std::uint32_t c, std::uint32_t out[2]) {
    const auto& v = f.curves[c].vertices;
    out[0] = v.front(), out[1] = v.back();
    return !f.curves[c].closed;
  };
  // Samples along every segment, at spacing at most D / 4.
  std::vector<std::uint32_t> near;
  for (const Seg& sg : segs) {
    const double len = dist(sg.a, sg.b);
    const int n = std::max(1, static_cast<int>(std::ceil(4 * len / D)));
    std::uint32_t mine[2];
    const bool open = ends(sg.curve, mine);
    for (int i = 0; i <= n; ++i) {
      const double u = double(i) / n;
      const Vec<3> p = mix(sg.a, sg.b, u);
      const double t = sg.arc + u * len;
      near.clear();
      const std::int64_t ci = cell(p[0]), cj = cell(p[1]), ck = cell(p[2]);
      for (std::int64_t x = ci - 1; x <= ci + 1; ++x)
        for (std::int64_t y = cj - 1; y <= cj + 1; ++y)
          for (std::int64_t z = ck - 1; z <= ck + 1; ++z) {
            const auto it = grid.find(key(x, y, z));
            if (it != grid.end()) near.insert(near.end(), it->second.begin(), it->second.end());
          }
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      double best = kInf;
      for (auto j : near) {
        const Seg& o = segs[j];
        double w = 0;
        const Vec<3> q = nearest_on(p, o.a, o.b, w);
        const double d = dist(p, q);
        if (!(d < D) || d >= best) continue;
        if (o.curve == sg.curve) {
          // Its own neighbourhood along the curve (both ways round a loop) does not count.
          // (A curve from a corner back to the same corner wraps round like a loop.)
          double along = std::abs(o.arc + w * dist(o.a, o.b) - t);
          const auto& cv = f.curves[sg.curve].vertices;
          if (f.curves[sg.curve].closed || cv.front() == cv.back())
            along = std::min(along, length[sg.curve] - along);
          if (along < 1.5 * d + 1e-12 * D) continue;
        } else {
          std::uint32_t theirs[2];
          bool meets_at_wide_corner = false;
          if (open && ends(o.curve, theirs))
            for (auto k : mine)
              for (auto l : theirs)
                if (k == l && d >= 0.5 * dist(p, s.vertices[k])) meets_at_wide_corner = true;
          if (meets_at_wide_corner) continue;
        }
        best = d;
      }
      if (best == kInf) continue;
      // The piece around the sample: half way to its neighbours on this segment.
      const Vec<3> from = mix(sg.a, sg.b, std::max(0.0, u - 0.5 / n));
      const Vec<3> to = mix(sg.a, sg.b, std::min(1.0, u + 0.5 / n));
      impl_->pieces.emplace_back(pt(from), pt(to));
      impl_->distance.push_back(best);
      if (best < impl_->closest) impl_->closest = best, impl_->closest_at = p;
    }
  }
  if (!impl_->pieces.empty()) {
    impl_->tree.insert(impl_->pieces.begin(), impl_->pieces.end());
    impl_->tree.build();
  }
}

double CloseFeatures::distance_in(const Box<3>& b) const {
  if (impl_->pieces.empty()) return kInf;
  std::vector<Tree::Primitive_id> hit;
  impl_->tree.all_intersected_primitives(K::Iso_cuboid_3(pt(b.lo), pt(b.hi)),
                                         std::back_inserter(hit));
  double best = kInf;
  for (const auto& id : hit)
    best = std::min(best, impl_->distance[static_cast<std::size_t>(id - impl_->pieces.begin())]);
  return best;
}

std::size_t CloseFeatures::pieces() const { return impl_->pieces.size(); }
double CloseFeatures::closest() const { return impl_->closest; }
Vec<3> CloseFeatures::closest_at() const { return impl_->closest_at; }

}  // namespace treemesh::mesh
