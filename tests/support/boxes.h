#pragma once
// Axis-parallel boxes as closed triangle surfaces (12 triangles each, outward), for tests of
// thin walls and gaps: one box, or several as one surface.
#include <array>
#include <vector>

#include "treemesh/geometry/surface.h"

namespace treemesh::testing {

/// Appends box [lo, hi] to s (8 vertices, 12 outward triangles).
inline void add_box(mesh::TriangleSurface& s, const Vec<3>& lo, const Vec<3>& hi) {
  const auto base = static_cast<std::uint32_t>(s.vertices.size());
  for (int k = 0; k < 8; ++k)
    s.vertices.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  // Faces as quads (corner bits), counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    s.triangles.push_back({base + q[0], base + q[1], base + q[2]});
    s.triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

inline mesh::TriangleSurface box_surface(const Vec<3>& lo, const Vec<3>& hi) {
  mesh::TriangleSurface s;
  add_box(s, lo, hi);
  return s;
}

}  // namespace treemesh::testing
