#pragma once
/// @file surface_deviation.h
/// How far the input surface inside a box is from flat: the 3D mesher refines its octree where
/// a cell's piece of surface bends more than a fraction of the cell (band_refine.h,
/// BandRefineParams::deviation; docs/mesh3d.md "Local refinement"), so that fillets and
/// rounded edges narrower than a cell, and creases below the feature angle, are followed by
/// the mesh's boundary triangles instead of being cut across.
///
/// Deviation in a box b: the triangles meeting b are clipped to it and split into smooth pieces
/// (connected across edges that are not feature edges: a crease the exact mode keeps does not
/// count as bending). For each piece, the plane through its area-weighted centroid with its
/// area-weighted normal; the piece's deviation is the largest distance of its clipped polygons'
/// corners from that plane (the surface inside b is the union of those polygons, so this is
/// the largest distance of any of its points). The box's deviation is the largest over its
/// pieces. A flat piece, however it is triangulated, has deviation 0; a fillet of radius R
/// across a box of side L has about 2/3 of its sag L^2 / (8 R) once R > L, and about
/// L * tan(turn / 2) / 4 while it is narrower than the box. Scan noise deviates by its
/// amplitude only.
/// Cost: one box query on an AABB tree of the triangles, and a clip per triangle found.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_features.h"

namespace treemesh::mesh {

class TREEMESH_API SurfaceDeviation {
 public:
  /// `features` (may be null: every edge joins) names the edges across which pieces do not
  /// join. s must outlive this.
  SurfaceDeviation(const TriangleSurface& s, const SurfaceFeatures* features);
  ~SurfaceDeviation();
  SurfaceDeviation(const SurfaceDeviation&) = delete;
  SurfaceDeviation& operator=(const SurfaceDeviation&) = delete;

  /// The surface's largest deviation from flat in box b (see the file comment), model units;
  /// 0 where b meets no triangle. Not for concurrent calls (it keeps scratch space).
  double deviation_in(const Box<3>& b) const;

 private:
  struct Impl;
  const TriangleSurface& s_;
  std::unique_ptr<Impl> impl_;  ///< an AABB tree of the triangles
  /// Per triangle and edge k (from corner k to corner k+1): the triangle across it, or -1
  /// across a feature edge.
  std::vector<std::array<std::int64_t, 3>> across_;
  // Scratch of deviation_in: the triangles met, their pieces (union-find), per piece the sums
  // of vector area, area-weighted centroid and area, the clipped corners and their pieces.
  mutable std::vector<std::size_t> hit_, parent_, owner_;
  mutable std::vector<std::array<double, 7>> sums_;
  mutable std::vector<Vec<3>> corners_;
};

}  // namespace treemesh::mesh
