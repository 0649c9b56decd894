#pragma once
// Meshes and helpers of the fem tests: the unit square, the L-shaped domain and the unit cube,
// meshed in-process by our meshers at a given size, and the least-squares convergence rate.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "treemesh/mesh2d/mesh2d.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/pslg/pslg_build.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::fem::testing {

/// The unit square, meshed with max_size h (exact octilinear templates: right isosceles).
inline mesh::TriMesh square_mesh(double h) {
  mesh::Mesh2dParams p;
  p.max_size = h;
  return mesh::mesh_pslg(mesh::pslg_from_polygons({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}), p);
}

/// A quadrilateral with no octilinear edge, so the hybrid mesher (templates + Delaunay strip)
/// runs; max_size h.
inline mesh::TriMesh skew_quad_mesh(double h) {
  mesh::Mesh2dParams p;
  p.max_size = h;
  return mesh::mesh_pslg(
      mesh::pslg_from_polygons({{{0.1, 0.1}, {1.7, 0.2}, {1.3, 1.1}, {0.2, 0.9}}}), p);
}

/// The L-shaped domain [-1, 1]^2 minus [0, 1] x [-1, 0] (re-entrant corner at the origin).
inline mesh::TriMesh lshape_mesh(double h) {
  mesh::Mesh2dParams p;
  p.max_size = h;
  return mesh::mesh_pslg(
      mesh::pslg_from_polygons({{{0, 0}, {0, -1}, {-1, -1}, {-1, 1}, {1, 1}, {1, 0}}}), p);
}

/// The L-shape graded toward its re-entrant corner: extra input vertices on the diagonal into
/// the domain at distances 2^-2 ... 2^-(levels + 1) from the corner (the quadtree refines around
/// them and grades away), max_size h elsewhere.
inline mesh::TriMesh graded_lshape_mesh(double h, int levels) {
  mesh::Pslg p =
      mesh::pslg_from_polygons({{{0, 0}, {0, -1}, {-1, -1}, {-1, 1}, {1, 1}, {1, 0}}});
  for (int k = 2; k <= levels + 1; ++k) {
    const double d = std::ldexp(1.0, -k) / std::sqrt(2.0);
    p.vertices.push_back({-d, d});
  }
  mesh::Mesh2dParams params;
  params.max_size = h;
  return mesh::mesh_pslg(p, params);
}

/// The unit cube [0, 1]^3 as a closed, outward-oriented triangle surface (12 triangles).
inline mesh::TriangleSurface cube_surface() {
  mesh::TriangleSurface s;
  for (int i = 0; i < 8; ++i) s.vertices.push_back({double(i & 1), double(i >> 1 & 1), double(i >> 2)});
  // Faces as quads (outward, counter-clockwise seen from outside), split in two.
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

/// The unit cube meshed with finest and largest cell side h (a uniform lattice).
inline mesh::TetMesh cube_mesh(double h) {
  mesh::Mesh3dParams p;
  p.min_size = h;
  p.max_size = h;
  return mesh::mesh_surface(cube_surface(), p);
}

/// The convergence rate against the mesh size N^(-1/Dim) (N = cells): -Dim times the
/// least-squares slope of log(error) over log(N).
inline double fitted_rate(const std::vector<double>& cells, const std::vector<double>& errors,
                          int dim) {
  const std::size_t n = cells.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(cells[i]), y = std::log(errors[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return -dim * slope;
}

}  // namespace treemesh::fem::testing
