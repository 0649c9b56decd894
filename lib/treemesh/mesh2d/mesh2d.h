#pragma once
/// @file mesh2d.h
/// The 2D mesher: PSLG (or point set) -> balanced quadtree refined around the input ->
/// de Berg templates in the leaves far from the input -> constrained Delaunay refinement of the
/// strip between them and the input -> one conforming triangle mesh (docs/mesh2d.md).
///
/// The method is the hybrid of docs/mesh2d.md: template triangles (exactly 45-45-90)
/// only in leaves whose square lies at least one cell size from every input feature and whose
/// centre is in the domain; the rest of the domain (the strip) is meshed by CGAL's
/// Delaunay_mesher_2 with the kept region's outer edges (hanging midpoints included) as
/// constraints. When the refinement splits such an interface edge, the kept leaf behind it joins
/// the strip and the strip is meshed again (the kept set only shrinks, so this terminates).

#include <cstddef>
#include <functional>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/geometry/pslg.h"
#include "treemesh/geometry/simplex_mesh.h"

namespace treemesh::mesh {

struct Mesh2dParams {
  /// Upper bound on cell sides and strip edge lengths (model units); <= 0: none. Default none.
  double max_size = 0;
  /// Optional local size bound (model units) at a point, combined with max_size (the smaller).
  std::function<double(const Vec<2>&)> size_function;
  /// Mesh the convex hull of the input (Triangle's -c) instead of the segment-enclosed domain.
  bool convex_hull = false;
  /// Strip quality target, degrees: CGAL's shape bound B = sin^2(min_angle). Default 30
  /// (20.7 is the proven termination bound of Ruppert/Chew refinement; 30 is what it reaches in
  /// practice away from small input angles).
  double min_angle = 30.0;
  /// Disk radius of the refinement rule, in cell sizes (feature_refine.h). Default 0.75.
  double disk_factor = 0.75;
  /// Strip edges are at most this factor times the side of the largest quadtree leaf holding the
  /// triangle's corners or centroid (the tree grades with the local feature size), so strip
  /// triangles match the kept cells next to them. Default 1.5.
  double strip_size_factor = 1.5;
  /// Rounds of "drop the cell behind a split interface edge". Default 20.
  int max_rounds = 20;
  /// When the input (with its hull edges, under convex_hull) is octilinear with integer
  /// coordinates (octilinear.h), use de Berg's exact templates-only mesher: every angle 45 or 90.
  /// Default true.
  bool exact = true;
  /// Optional progress callback (stages "refine", "strip").
  ProgressFn progress;
};

struct Mesh2dStats {
  std::size_t leaves = 0;              ///< quadtree leaves after balancing
  std::size_t kept_leaves = 0;         ///< leaves meshed by templates
  std::size_t template_triangles = 0;  ///< triangles from templates
  std::size_t strip_triangles = 0;     ///< triangles from the strip refinement
  std::size_t dropped_leaves = 0;      ///< kept leaves moved to the strip (split interface edges)
  int rounds = 0;                      ///< strip meshing rounds
  int depth = 0;                       ///< quadtree depth
  bool exact = false;                  ///< meshed by the exact octilinear mesher
  double refine_s = 0, strip_s = 0, assemble_s = 0;
};

/// Meshes the domain of a PSLG (Triangle's rules, input_domain.h). Every input vertex is a mesh
/// vertex, every input segment a union of mesh edges; segment markers go to `boundary` (every
/// boundary edge, and interior segments once), regional attributes to `cell_region`.
/// The cells [0, stats.template_triangles) are the template triangles (exactly right isosceles).
/// Precondition: check_pslg(pslg) passes. @throws InputError (no enclosed region, features too
/// close), ParameterError (bad parameters).
TREEMESH_API TriMesh mesh_pslg(const Pslg& pslg, const Mesh2dParams& params = {},
                               Mesh2dStats* stats = nullptr);

/// A PSLG for a point set: the points plus the outline of their bounding box grown by
/// `margin` times its larger extent on every side (marker 1). Default margin 0.1.
TREEMESH_API Pslg pslg_for_points(const std::vector<Vec<2>>& points, double margin = 0.1);

}  // namespace treemesh::mesh
