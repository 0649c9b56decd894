// Building a Pslg from closed polygons or from bare points (pslg_build.h): the in-code
// counterpart of io/poly_reader, filling the same fields with file provenance left empty.

#include "treemesh/pslg/pslg_build.h"

#include <cstdint>
#include <string>

#include "treemesh/core/error.h"

namespace treemesh::mesh {

namespace {

void add_vertex(Pslg& p, const Vec<2>& x) {
  p.vertices.push_back(x);
  p.vertex_attributes.emplace_back();
  p.vertex_markers.push_back(0);
  p.vertex_line.push_back(0);
}

Pslg empty_pslg() {
  Pslg p;
  p.first_index = 1;  // code-built: elements are numbered from 1 in messages
  return p;
}

}  // namespace

Pslg pslg_from_polygons(const std::vector<std::vector<Vec<2>>>& rings,
                        const std::vector<Vec<2>>& holes) {
  Pslg p = empty_pslg();
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& ring = rings[r];
    std::size_t n = ring.size();
    if (n >= 2 && ring.front() == ring.back()) --n;  // explicitly closed ring
    if (n < 3)
      throw InputError("ring " + std::to_string(r + 1) + " has " + std::to_string(n) +
                       (n == 1 ? " point" : " points") +
                       "; a closed polygon needs at least 3");
    const auto first = static_cast<std::uint32_t>(p.vertices.size());
    for (std::size_t i = 0; i < n; ++i) add_vertex(p, ring[i]);
    for (std::size_t i = 0; i < n; ++i) {
      const auto a = first + static_cast<std::uint32_t>(i);
      const auto b = first + static_cast<std::uint32_t>((i + 1) % n);
      p.segments.push_back({a, b});
      p.segment_markers.push_back(static_cast<int>(r + 1));
      p.segment_line.push_back(0);
    }
  }
  p.holes = holes;
  p.hole_line.assign(holes.size(), 0);
  return p;
}

Pslg pslg_from_points(const std::vector<Vec<2>>& points) {
  Pslg p = empty_pslg();
  p.vertices.reserve(points.size());
  for (const auto& x : points) add_vertex(p, x);
  return p;
}

}  // namespace treemesh::mesh
