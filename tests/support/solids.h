#pragma once
// Closed surfaces built in code for the 3D tests.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "treemesh/geometry/surface.h"

namespace treemesh::testing {

/// A cylinder of radius 1 and height 2 with n sides, caps fanned from a centre vertex (ring
/// vertices 0..n-1 then the centre n at z = 0, the same from n + 1 at z = 2), outward, tag 0.
inline mesh::TriangleSurface faceted_cylinder(int n) {
  mesh::TriangleSurface s;
  for (double z : {0.0, 2.0}) {
    for (int k = 0; k < n; ++k)
      s.vertices.push_back(
          {std::cos(2 * std::numbers::pi * k / n), std::sin(2 * std::numbers::pi * k / n), z});
    s.vertices.push_back({0, 0, z});  // the centre (not on the outline: the sides skip it)
  }
  const auto m = static_cast<std::uint32_t>(n);
  const std::uint32_t top = m + 1;
  for (std::uint32_t i = 0; i < m; ++i) {
    const std::uint32_t j = (i + 1) % m;
    s.triangles.push_back({m, j, i});
    s.triangles.push_back({m + top, i + top, j + top});
    s.triangles.push_back({i, j, j + top});
    s.triangles.push_back({i, j + top, i + top});
  }
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

}  // namespace treemesh::testing
