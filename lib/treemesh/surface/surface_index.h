#pragma once
/// @file surface_index.h
/// Spatial queries on a closed triangle surface for the 3D mesher, on CGAL's AABB tree:
/// inside/outside (ray parity with exact predicates, CGAL's Side_of_triangle_mesh: independent
/// of the triangles' orientation, and nested components alternate, so a component inside
/// another is a cavity: the even-odd rule), box and segment intersection, nearest triangle.
/// The loose octree of issue 5 is meant to compete with this later.

#include <cstddef>
#include <functional>
#include <memory>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::mesh {

class TREEMESH_API SurfaceIndex {
 public:
  /// @throws InputError when the triangles do not form a polygon mesh CGAL can build (run
  /// check_closed_surface first for a precise message).
  explicit SurfaceIndex(const TriangleSurface& s);
  ~SurfaceIndex();
  SurfaceIndex(SurfaceIndex&&) noexcept;

  /// +1 inside, -1 outside, 0 on the surface (exact predicates). O(log T) typical.
  int side(const Vec<3>& p) const;
  /// Does the closed box meet a triangle? O(log T + k).
  bool meets(const Box<3>& b) const;
  /// Fraction t in [0, 1] of the first crossing of segment in -> out (in inside, out outside)
  /// with the surface, measured from `in`; 0.5 if none is found (round-off at a tangency).
  double first_crossing(const Vec<3>& in, const Vec<3>& out) const;
  /// The distance from `from` to the nearest point where segment from -> to meets a triangle
  /// of the surface that `accept` (given its index into TriangleSurface::triangles; null: all)
  /// accepts; +infinity when there is none. O(log T + k); a segment that meets nothing's box
  /// costs one box test at the root.
  double nearest_hit(const Vec<3>& from, const Vec<3>& to,
                     const std::function<bool(std::size_t)>& accept = {}) const;
  /// The triangle nearest to p (index into TriangleSurface::triangles).
  std::size_t nearest_triangle(const Vec<3>& p) const;
  /// The surface's bounding box.
  Box<3> bbox() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace treemesh::mesh
