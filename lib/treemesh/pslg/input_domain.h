#pragma once
/// @file input_domain.h
/// Which points of the plane belong to the domain of a PSLG, and to which region, with
/// Triangle's rules (`triangle -p`): the domain is the part of the plane enclosed by segments;
/// everything reachable from the outside of the convex hull without crossing a segment is
/// exterior (with `convex_hull`, nothing is: the hull closes the domain); everything reachable
/// from a hole point without crossing a segment is removed; a region point gives its attribute
/// and area bound to everything reachable from it without crossing a segment.
///
/// Implementation: a constrained Delaunay triangulation of the input (CGAL, exact predicates)
/// whose faces are flood-filled across unconstrained edges; queries locate the point.

#include <memory>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/pslg.h"

namespace treemesh::mesh {

struct DomainPoint {
  bool inside = false;    ///< in the domain (not exterior, not in a hole)
  int region = 0;         ///< region id (0 = none): the regional attribute when every region's
                          ///< attribute is an integer, else the region's 1-based file order
  double max_area = -1;   ///< area bound of the region, negative = none
};

class TREEMESH_API InputDomain {
 public:
  /// @throws InputError when no part of the plane is enclosed (open segments, no `convex_hull`).
  InputDomain(const Pslg& pslg, bool convex_hull);
  ~InputDomain();
  InputDomain(InputDomain&&) noexcept;

  /// Classification of p. Points on a segment get the side of the face CGAL locates them in.
  DomainPoint classify(const Vec<2>& p) const;
  /// True when some region has an area bound (the mesher then looks regions up per cell).
  bool has_area_bounds() const { return has_area_bounds_; }
  /// Area of the domain (sum of the input triangulation's domain faces).
  double area() const { return area_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool has_area_bounds_ = false;
  double area_ = 0;
};

/// Triangle's `-c` as input: `p` plus its convex hull's edges that are not segments yet, as
/// segments with marker 1 (Triangle's marker for hull edges). Hull edges run between
/// consecutive hull vertices, collinear ones included, so no vertex lies inside one. The hull
/// of a valid PSLG (check_pslg) is computed with exact predicates (CGAL). O(V log V + S).
TREEMESH_API Pslg close_with_convex_hull(const Pslg& p);

}  // namespace treemesh::mesh
