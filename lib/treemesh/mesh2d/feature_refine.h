#pragma once
/// @file feature_refine.h
/// Refines a quadtree around the features of a PSLG (its vertices and segments), the first step
/// of the 2D mesher (docs/mesh2d.md):
///
///   split a leaf (side h, centre c) while h exceeds the local size bound, or the disk of radius
///   `disk_factor` * h (default 0.75) around c meets two features that share no input vertex.
///
/// Two features share a vertex when they are the same vertex, a vertex and a segment ending at
/// it, or two segments with a common endpoint. Features that share no vertex are a positive
/// distance apart in a valid PSLG (check_pslg), so the rule terminates. Afterwards the tree is
/// face balanced. For every leaf the features within one cell size of its square (the square
/// grown by h on each side) are kept: a leaf with none is far enough from the input for a
/// template (quad_templates.h).

#include <functional>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/geometry/pslg.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::mesh {

struct FeatureRefineParams {
  /// Radius of the disk around a cell centre, in cell sizes. Default 0.75.
  double disk_factor = 0.75;
  /// Local bound on the cell side at a point (infinity = none). Default: none.
  std::function<double(const Vec<2>&)> size_bound;
  /// Optional: is a point in the domain? When given, the size bound splits only cells that meet
  /// a feature (within one cell size) or whose centre is in the domain: a cell with no feature
  /// near lies wholly on one side of the boundary, so exterior cells stay coarse.
  std::function<bool(const Vec<2>&)> inside;
  /// Depth limit. Default 40; exceeding it is an InputError (features too close).
  int max_depth = 40;
};

struct RefinedQuadtree {
  tree::Quadtree tree;
  /// Feature ids near each node, indexed by NodeId (meaningful for leaves): vertex i is id i,
  /// segment s is id #vertices + s. Empty: no feature within one cell size of the leaf.
  std::vector<std::vector<std::uint32_t>> near;
};

/// @throws InputError when the depth limit is reached (names the place).
TREEMESH_API RefinedQuadtree refine_around_features(const Pslg& pslg,
                                                    const FeatureRefineParams& params);

}  // namespace treemesh::mesh
