#pragma once
/// @file polyline.h
/// A feature curve as a polyline with arc lengths (mesh3d/feature_match.h, curve_chords.h): the
/// point at an arc length, the arc length of the nearest point, and the piece between two arc
/// lengths. Internal to the exact-boundary mode.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "treemesh/core/vec.h"

namespace treemesh::mesh::detail {

struct Polyline {
  std::vector<Vec<3>> p;
  std::vector<double> arc;  ///< arc[k]: length up to p[k]

  explicit Polyline(std::vector<Vec<3>> points) : p(std::move(points)) {
    arc.assign(1, 0);
    for (std::size_t k = 1; k < p.size(); ++k)
      arc.push_back(arc.back() + std::sqrt(d2(p[k - 1], p[k])));
  }
  double length() const { return arc.back(); }
  /// A loop repeats its first point last.
  bool closed() const { return p.size() > 2 && p.front() == p.back(); }

  /// The point at arc length t (clamped to the curve).
  Vec<3> at(double t) const {
    t = std::clamp(t, 0.0, length());
    std::size_t k =
        static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), t) - arc.begin());
    k = std::clamp<std::size_t>(k, 1, p.size() - 1);
    const double len = arc[k] - arc[k - 1];
    const double u = len > 0 ? (t - arc[k - 1]) / len : 0;
    if (u <= 0) return p[k - 1];
    if (u >= 1) return p[k];
    Vec<3> q;
    for (int a = 0; a < 3; ++a) q[a] = p[k - 1][a] + u * (p[k][a] - p[k - 1][a]);
    return q;
  }

  /// The arc length of the point of the curve nearest to x (the first of equals).
  double arc_of(const Vec<3>& x) const {
    double best = 1e300, t = 0;
    for (std::size_t k = 1; k < p.size(); ++k) {
      const double len = arc[k] - arc[k - 1];
      double u = 0;
      if (len > 0) {
        double dot = 0;
        for (int a = 0; a < 3; ++a) dot += (x[a] - p[k - 1][a]) * (p[k][a] - p[k - 1][a]);
        u = std::clamp(dot / (len * len), 0.0, 1.0);
      }
      Vec<3> q;
      for (int a = 0; a < 3; ++a) q[a] = p[k - 1][a] + u * (p[k][a] - p[k - 1][a]);
      const double d = d2(q, x);
      if (d < best) best = d, t = arc[k - 1] + u * len;
    }
    return t;
  }

  /// The curve from arc length lo to hi (lo < hi): its ends and the points between.
  std::vector<Vec<3>> piece(double lo, double hi) const {
    std::vector<Vec<3>> w{at(lo)};
    for (std::size_t k = 0; k < p.size(); ++k)
      if (arc[k] > lo && arc[k] < hi) w.push_back(p[k]);
    w.push_back(at(hi));
    return w;
  }

  static double d2(const Vec<3>& a, const Vec<3>& b) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
    return d;
  }
};

}  // namespace treemesh::mesh::detail
