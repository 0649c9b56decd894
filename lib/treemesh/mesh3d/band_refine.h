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
///
/// Local refinement (extra_depth > 0 and a thickness or deviation function): a cell at the
/// finest level or below it, above depth + extra_depth, is split further when its box grown by
/// 2 of its children's sides meets the surface and
///   - the thickness there (e.g. ThinParts) is below 2 of its own sides (walls and gaps get at
///     least two cells across), or
///   - the surface there deviates from flat (e.g. SurfaceDeviation) by more than
///     max_deviation of its own side (fillets and soft creases narrower than a cell).
/// The surface then crosses the level changes, which stuffing allows with
/// StuffingParams::graded_surface only.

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
  /// Local refinement below the finest level (file comment): at most extra_depth more levels,
  /// where thickness(box) (the surface's smallest wall or gap in the box, +infinity for none)
  /// is below twice the cell's side.
  int extra_depth = 0;
  std::function<double(const Box<3>&)> thickness;
  /// The surface's deviation from flat in a box (model units, 0 for none), and the largest
  /// allowed, as a fraction of the cell's side (file comment). Null: no such rule.
  std::function<double(const Box<3>&)> deviation;
  double max_deviation = 0.3;
  ProgressFn progress;                    ///< stage "tree", done = leaves so far
  /// Stop with a LimitError once the tree has more leaves than this (mesh_limits.h derives it
  /// from max_memory), checked as the refinement goes.
  std::size_t max_leaves = static_cast<std::size_t>(-1);
  std::size_t max_memory = 0;  ///< the memory bound behind max_leaves, bytes, for the message
};

/// The finest side used for a bound h > 0: the largest power of two not above h.
TREEMESH_API double finest_side_for(double h);

/// The root cube of the band octree: finest side hf = the largest power of two <= h_req, side =
/// hf * 2^depth the smallest that covers the bounding box's largest extent with a margin of 3
/// finest cells on every side, origin on the finest grid, the box centred. Shared by the serial
/// mesher (mesh3d.cpp) and the distributed one (distributed/band_forest.h), so that both refine
/// the same cube. Precondition: h_req > 0 finite, bbox non-empty.
struct BandRoot {
  Vec<3> origin{};
  double side = 1;
  int depth = 0;
  double finest_side = 1;
};
TREEMESH_API BandRoot band_root(const Box<3>& bbox, double h_req);

/// Why the band rule splits a cell (above the finest level) with box b holding points_in_cell of
/// the refine_points: the rules of the file comment, tested in that order.
enum class BandSplit { none, max_size, band, points, size_function };
TREEMESH_API BandSplit band_split(const SurfaceIndex& index, const BandRefineParams& p,
                                  const Box<3>& b, std::size_t points_in_cell);

/// The refined octree (not balanced). point_splits: cells split for the refine_points only;
/// thin_splits: cells split below the finest level (local refinement), of them
/// deviation_splits for the deviation rule only.
/// @throws LimitError when the leaves pass max_leaves.
TREEMESH_API tree::Octree refine_band(const SurfaceIndex& index, const BandRefineParams& p,
                                      std::size_t* point_splits = nullptr,
                                      std::size_t* thin_splits = nullptr,
                                      std::size_t* deviation_splits = nullptr);

}  // namespace treemesh::mesh
