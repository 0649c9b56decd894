#pragma once
/// @file thin_parts.h
/// Where the input surface comes closer to itself than a given distance: thin walls (material
/// thinner than that) and narrow gaps (two parts of the surface facing each other across empty
/// space). The 3D mesher refines its octree there (band_refine.h, BandRefineParams::thickness;
/// docs/mesh3d.md "Local refinement"), so that such parts get cells a fraction of their width
/// instead of being lost or joined along an edge.
///
/// Thickness at a point of a triangle: the distance along the triangle's normal line, either
/// way, to another part of the surface that faces it (a triangle whose normal is more than 120
/// degrees from this one's, with the surface's orientation: the other side of a wall or a gap,
/// the other face of a wedge sharper than 60 degrees; a 90-degree crease is not thin), only
/// distances below max_distance looked for,
/// taken at seven samples: the centroid and the points 1/2 and 7/8 of the way from it to each
/// corner. A triangle thin at all seven is thin as a whole (a wall; its thickness is its
/// largest sample's); one thin at some is split in four, recursively, down to pieces no larger
/// than max_distance (those keep their thinnest sample's thickness): a wedge's sharp edge or a
/// needle's tip is thin only near it. Cost: 14 segment queries on the surface's AABB tree per
/// triangle and piece (in parallel), most of them a single box test that fails.

#include <cstddef>
#include <memory>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {

class TREEMESH_API ThinParts {
 public:
  /// Precondition: max_distance > 0 finite.
  ThinParts(const TriangleSurface& s, const SurfaceIndex& index, double max_distance);
  ~ThinParts();
  ThinParts(const ThinParts&) = delete;
  ThinParts& operator=(const ThinParts&) = delete;

  /// The smallest thickness of the thin pieces that meet box b; +infinity when none does.
  double thickness_in(const Box<3>& b) const;
  /// The input triangles with a thin piece, and the pieces.
  std::size_t thin_triangles() const;
  std::size_t thin_pieces() const;
  /// The smallest thickness found (+infinity when no triangle is thin) and where (a sample point).
  double thinnest() const;
  Vec<3> thinnest_at() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace treemesh::mesh
