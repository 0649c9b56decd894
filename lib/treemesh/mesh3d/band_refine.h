#pragma once
/// @file band_refine.h
/// The 3D mesher's octree (mesh3d.h, docs/mesh3d.md): a cubic root refined, depth first, to the
/// finest level in a band around the surface, and further where a size bound or given points
/// ask for it. Balancing is the caller's next step (tree/balance.h).
///
/// A cell above the finest level is split when
///   - its side exceeds max_size (> 0), or
///   - its box grown by 2 finest sides meets the surface (the band; SurfaceIndex::meets), or
///   - it holds two or more refine_points (the lecture's point octree with bucket capacity 1,
///     the finest level as depth limit; the tie p[a] == mid goes to the low child), or
///   - its side exceeds size_function(centre) (finite, > 0) and the centre is inside the surface
///     or the cell is in the band.
/// The finest side is side / 2^depth; with the band rule every cell within 2 finest sides of the
/// surface is a finest leaf, which is what stuffing needs (docs/mesh3d.md).

#include <cstddef>
#include <functional>
#include <span>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/core/vec.h"
#include "treemesh/surface/surface_index.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::mesh {

struct BandRefineParams {
  Vec<3> origin{};  ///< the root's lower corner
  double side = 1;  ///< the root's side
  int depth = 0;    ///< the finest level
  double max_size = 0;
  std::function<double(const Vec<3>&)> size_function;
  std::span<const Vec<3>> refine_points;  ///< points outside the root are ignored
  ProgressFn progress;                    ///< stage "tree", done = leaves so far
  /// Stop with a LimitError once the tree has more leaves than this (mesh_limits.h derives it
  /// from max_memory), checked as the refinement goes.
  std::size_t max_leaves = static_cast<std::size_t>(-1);
  std::size_t max_memory = 0;  ///< the memory bound behind max_leaves, bytes, for the message
};

/// The refined octree (not balanced). point_splits: cells split for the refine_points only.
/// @throws LimitError when the leaves pass max_leaves.
TREEMESH_API tree::Octree refine_band(const SurfaceIndex& index, const BandRefineParams& p,
                                      std::size_t* point_splits = nullptr);

}  // namespace treemesh::mesh
