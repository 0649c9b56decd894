#pragma once
/// @file close_features.h
/// Where feature curves come close to each other: two curves closer than a given distance
/// (the two edges of a face narrower than that, the edges of a thin rod), or one curve close to
/// itself far along it (a hairpin, a small hole's rim seen across). The 3D mesher's exact mode
/// refines its octree there (band_refine.h thickness rule; docs/mesh3d.md "Local refinement"),
/// so that each curve finds boundary vertices of its own instead of two curves competing for
/// one row of them.
///
/// Each curve is sampled at spacing at most max_distance / 4 (and at its vertices). For a sample
/// p, the nearest point q of every other piece of curve within max_distance counts, except
///   - on the same curve, points less than 1.5 |p - q| away along it (its own neighbourhood), and
///   - on a curve that shares an end corner k with p's, points with |p - q| >= |p - k| / 2
///     (two curves leaving a corner at more than 30 degrees are close only because they meet;
///     a sharper pair counts).
/// The piece of curve around each close sample (half way to its neighbouring samples) keeps the
/// distance; pieces go into an AABB tree, and distance_in(box) answers per box.
/// Cost: a hash grid of the curves' segments, a few segment tests per sample.

#include <cstddef>
#include <memory>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/surface/surface_features.h"

namespace treemesh::mesh {

class TREEMESH_API CloseFeatures {
 public:
  /// Precondition: max_distance > 0 finite.
  CloseFeatures(const TriangleSurface& s, const SurfaceFeatures& f, double max_distance);
  ~CloseFeatures();
  CloseFeatures(const CloseFeatures&) = delete;
  CloseFeatures& operator=(const CloseFeatures&) = delete;

  /// The smallest distance of the close pieces that meet box b; +infinity when none does.
  double distance_in(const Box<3>& b) const;
  /// The close pieces, the smallest distance found (+infinity for none) and where.
  std::size_t pieces() const;
  double closest() const;
  Vec<3> closest_at() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace treemesh::mesh
