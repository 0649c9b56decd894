// The default boundary mode of a surface (boundary_choice.h).
#include "treemesh/mesh3d/boundary_choice.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "treemesh/core/error.h"
#include "treemesh/geometry/surface_edges.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {

double first_finest_side(const TriangleSurface& s, double min_size) {
  if (min_size > 0) return finest_side_for(min_size);
  if (s.vertices.empty()) throw InputError("the surface has no vertices");
  Vec<3> lo = s.vertices[0], hi = s.vertices[0];
  for (const auto& p : s.vertices)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, hi[a] - lo[a]);
  if (!(extent > 0)) throw InputError("the surface is flat or a point: nothing to mesh");
  return finest_side_for(extent / kDefaultCellsAcross);
}

BoundaryChoice default_boundary(const TriangleSurface& s, const FeatureParams& features,
                                double cell) {
  if (!(cell > 0)) throw ParameterError("default_boundary: cell must be > 0");
  BoundaryChoice c;
  char buf[160];
  c.group_border_edges = group_border_edges(s);
  if (c.group_border_edges > 0 || !features.user_edges.empty()) {
    c.mode = BoundaryMode::exact;
    c.reason = c.group_border_edges > 0
                   ? std::to_string(c.group_border_edges) + " edges between boundary groups"
                   : "feature edges listed by the user";
    return c;
  }
  if (features.feature_angle <= 0) {
    c.reason = "no feature angle, no boundary groups";
    return c;
  }
  const SurfaceIndex index(s);
  const SurfaceFeatures f = detect_features(s, index, features);
  c.feature_curves = f.curves.size();
  c.feature_corners = f.corners.size();
  double length = 0;
  for (const auto& e : f.edges)
    length += std::sqrt(squared_distance<3>(s.vertices[e.a], s.vertices[e.b]));
  c.feature_length_cells = length / cell;
  if (f.curves.empty() || !(c.feature_length_cells > 0)) {
    c.reason = "no feature curves, no boundary groups";
    return c;
  }
  c.corners_per_cell = static_cast<double>(c.feature_corners) / c.feature_length_cells;
  if (c.corners_per_cell <= kExactDefaultCornersPerCell) {
    c.mode = BoundaryMode::exact;
    if (c.feature_corners == 0)
      std::snprintf(buf, sizeof buf, "%zu feature curves without corners", c.feature_curves);
    else
      std::snprintf(buf, sizeof buf, "%zu feature curves, a corner every %.1f cells",
                    c.feature_curves, 1 / c.corners_per_cell);
  } else {
    std::snprintf(buf, sizeof buf,
                  "creases with a corner every %.1f cells (under %.0f: noise, as on scans)",
                  1 / c.corners_per_cell, 1 / kExactDefaultCornersPerCell);
  }
  c.reason = buf;
  return c;
}

}  // namespace treemesh::mesh
