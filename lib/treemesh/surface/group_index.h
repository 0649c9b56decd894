#pragma once
/// @file group_index.h
/// Nearest points on the triangles of one boundary group (one triangle_tag value; tag 0 for the
/// triangles past the end of triangle_tag, all of them when it is empty) of a surface:
/// where the exact-boundary mode puts a boundary vertex of that group (mesh3d/feature_match.h)
/// and how its validator checks it (check/exact_boundary.h). One CGAL AABB tree per tag, built
/// on first use. The closest point is computed on the nearest triangle itself (its plane, edge
/// or corner), so a point of a flat group lands on that group's plane to round-off.

#include <cstddef>
#include <map>
#include <memory>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::mesh {

class TREEMESH_API GroupIndex {
 public:
  explicit GroupIndex(const TriangleSurface& s);
  ~GroupIndex();
  GroupIndex(const GroupIndex&) = delete;
  GroupIndex& operator=(const GroupIndex&) = delete;

  /// Does the surface have triangles with this tag?
  bool has(int tag) const;
  /// Builds the tree of every tag now (otherwise each is built on first use). After it, the
  /// const queries below may run on several threads at once.
  void build_trees() const;
  /// The closest point to p on the triangles of `tag`, and its squared distance.
  /// Without triangles of `tag`: p itself, at squared distance 1e300.
  Vec<3> closest(int tag, const Vec<3>& p, double* squared_distance = nullptr,
                 std::size_t* triangle = nullptr) const;
  /// closest() with a hint: `hint` is a surface triangle of `tag` near p (e.g. where p's vertex
  /// was last put), which bounds the search from the start instead of the nearest-neighbour
  /// guess (cheaper when it is close; the same point, up to ties). A hint that is not of `tag`
  /// is ignored.
  Vec<3> closest_near(int tag, const Vec<3>& p, std::size_t hint, double* squared_distance,
                      std::size_t* triangle) const;
  /// Is p within distance `tol` of a triangle of `tag`? The same answer as
  /// closest(tag, p, &d2) with d2 <= tol^2, from a box query (the triangles whose boxes meet p's
  /// box of half side tol), which is several times cheaper than the closest-point search.
  /// Without triangles of `tag`: false.
  bool within(int tag, const Vec<3>& p, double tol) const;

 private:
  struct Tree;
  /// The tree of `tag`, built on first use; null when no triangle has the tag.
  const Tree* tree(int tag) const;
  const TriangleSurface& s_;
  std::vector<int> tags_;  ///< the tags that occur, sorted
  mutable std::map<int, std::unique_ptr<Tree>> trees_;
};

/// The closest point to p on triangle (a, b, c) (Ericson's region test, in doubles).
TREEMESH_API Vec<3> closest_on_triangle(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b,
                                        const Vec<3>& c);

/// The closest point to p on segment [a, b], with its parameter t in [0, 1].
TREEMESH_API Vec<3> closest_on_segment(const Vec<3>& p, const Vec<3>& a, const Vec<3>& b,
                                       double* t = nullptr);

}  // namespace treemesh::mesh
