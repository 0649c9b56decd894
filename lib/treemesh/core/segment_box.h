#pragma once
/// @file segment_box.h
/// Does a segment meet a closed axis-aligned box? Liang-Barsky clipping, O(Dim). Exact when the
/// coordinates are dyadic and the divisions exact (quadtree cells and integer inputs); otherwise
/// a floating-point test, used only where a few ulps do not matter (candidate lists).

#include <algorithm>

#include "treemesh/core/vec.h"

namespace treemesh {

template <int Dim>
bool segment_meets_box(const Vec<Dim>& a, const Vec<Dim>& e, const Box<Dim>& b) {
  double t0 = 0, t1 = 1;
  for (int ax = 0; ax < Dim; ++ax) {
    const double d = e[ax] - a[ax];
    if (d == 0) {
      if (a[ax] < b.lo[ax] || a[ax] > b.hi[ax]) return false;
      continue;
    }
    double ta = (b.lo[ax] - a[ax]) / d, tb = (b.hi[ax] - a[ax]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace treemesh
