#pragma once
/// @file vec.h
/// Fixed-size point/vector and axis-aligned box types shared by every module.

#include <array>
#include <cmath>
#include <cstddef>

namespace treemesh {

/// A point or vector in Dim dimensions (Dim = 2 or 3), coordinates in model units.
template <int Dim>
using Vec = std::array<double, Dim>;

/// Closed axis-aligned box [lo, hi] (per axis lo <= hi for a non-empty box).
template <int Dim>
struct Box {
  Vec<Dim> lo{};
  Vec<Dim> hi{};

  /// True when every coordinate of p lies in [lo, hi].
  bool contains(const Vec<Dim>& p) const {
    for (int a = 0; a < Dim; ++a)
      if (p[a] < lo[a] || p[a] > hi[a]) return false;
    return true;
  }
  /// True when the closed boxes share at least one point.
  bool intersects(const Box& o) const {
    for (int a = 0; a < Dim; ++a)
      if (o.hi[a] < lo[a] || o.lo[a] > hi[a]) return false;
    return true;
  }
  /// Squared Euclidean distance from p to the box (0 inside).
  double squared_distance(const Vec<Dim>& p) const {
    double s = 0;
    for (int a = 0; a < Dim; ++a) {
      double d = 0;
      if (p[a] < lo[a]) d = lo[a] - p[a];
      else if (p[a] > hi[a]) d = p[a] - hi[a];
      s += d * d;
    }
    return s;
  }
};

/// Squared Euclidean distance between two points.
template <int Dim>
double squared_distance(const Vec<Dim>& a, const Vec<Dim>& b) {
  double s = 0;
  for (int i = 0; i < Dim; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

/// True when every coordinate is finite (no NaN, no infinity).
template <int Dim>
bool is_finite(const Vec<Dim>& p) {
  for (double c : p)
    if (!std::isfinite(c)) return false;
  return true;
}

}  // namespace treemesh
