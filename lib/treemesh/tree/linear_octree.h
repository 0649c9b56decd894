#pragma once
/// @file linear_octree.h
/// The linear (leaf-only, Morton-ordered) point quadtree/octree: the same tree as the lecture's
/// pointer-based `Orthtree` (orthtree.h) for the same points, bucket capacity k and max depth D,
/// stored as its leaves in Morton order, each a contiguous range of Morton keys and of the
/// sorted point ids. See docs/tree.md, "The linear octree".
///
/// Keys
/// ----
/// The root cube is `Orthtree::root_cube_for` of the points' bounding box. Every point is
/// quantised, exactly and under the lecture's tie rule (p[a] <= mid[a] goes low), to its cell at
/// the key level q = D; its key is the Morton code of that cell, bit `Dim * j + a` being bit j of
/// the cell's integer coordinate on axis a, so the top `Dim * l` bits are the key of its cell at
/// level l, and sorting by key is the depth-first order of the pointer tree (child slot
/// `x + 2 y + 4 z`, orthtree.h). Keys are 64-bit: D <= 31 in 2D and D <= 21 in 3D
/// (`kMaxKeyLevels`).
///
/// Leaves
/// ------
/// Leaf i (0 <= i < leaf_count()) is the cell of level `leaf_level(i)` whose lowest level-q
/// cell has key `leaf_key(i)` (the anchor); it covers the keys
/// [leaf_key(i), leaf_key(i) + 2^(Dim (q - leaf_level(i)))). The leaves, empty ones included,
/// partition the root, and leaf_key is increasing. The points of leaf i are
/// `leaf_points(i)`: input indices in increasing order. A cell splits exactly when it holds more
/// than k points and is above level D (the lecture's rule), so duplicates deeper than that stay
/// together in a leaf at level D. A tree from `balance` (linear_balance.h) also splits cells
/// for 2:1 balance; its leaves then hold at most k points unless at level D, but may hold fewer
/// than their parent's split rule would say.
///
/// The tree refers to the caller's points by index and does not keep them.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/uninitialised_vector.h"
#include "treemesh/core/vec.h"

namespace treemesh::tree {

/// Parameters of `LinearOrthtree::build`. Every field has a documented default.
struct LinearOrthtreeParams {
  /// Bucket capacity k >= 1: a leaf holds at most k points unless it is at max_depth. Default 1.
  std::uint32_t capacity = 1;
  /// Maximum leaf depth D, 0 <= D <= kMaxKeyLevels (21 in 3D, 31 in 2D), and no deeper than the
  /// root cube represents exactly (`Orthtree::max_representable_depth`). -1 (default): the
  /// largest such depth.
  int max_depth = -1;
  /// Threads: 1 serial, 0 the current TBB arena's (all cores outside one). The result is the
  /// same for every count.
  int threads = 1;
};

template <int Dim>
class TREEMESH_API LinearOrthtree {
  static_assert(Dim == 2 || Dim == 3, "LinearOrthtree is instantiated for Dim = 2 and 3 only");

 public:
  static constexpr int kDim = Dim;
  static constexpr int kChildren = 1 << Dim;
  /// The deepest key level a 64-bit Morton key holds.
  static constexpr int kMaxKeyLevels = Dim == 2 ? 31 : 21;
  using Point = Vec<Dim>;
  using Key = std::uint64_t;
  using PointId = std::uint32_t;
  using Coord = std::array<std::uint64_t, Dim>;
  static constexpr std::size_t kNoLeaf = static_cast<std::size_t>(-1);

  /// An empty tree (no leaves).
  LinearOrthtree() = default;

  /// Builds the tree of `points` (at most 2^32 - 2), root cube as `Orthtree::build` chooses it.
  /// Time O(n (1 + d / 3)) for depth d, one pass over the points out of cache; see docs/tree.md.
  /// @throws InputError for an empty set, a NaN/Inf coordinate (naming the point), or two or
  ///         more points that are all identical; ParameterError for capacity 0 or a max_depth
  ///         out of range (naming the limit).
  static LinearOrthtree build(std::span<const Point> points,
                              const LinearOrthtreeParams& params = {});

  // ---- geometry --------------------------------------------------------------------------
  const Point& origin() const { return origin_; }
  double side() const { return side_; }
  /// Side length of a cell at `level`.
  double side(int level) const;
  std::uint32_t capacity() const { return capacity_; }
  int max_depth() const { return max_depth_; }
  /// The key level q (= max_depth): keys count cells of this level.
  int key_level() const { return max_depth_; }

  // ---- leaves ----------------------------------------------------------------------------
  std::size_t leaf_count() const { return level_.size(); }
  /// Number of points (input size).
  std::size_t size() const { return order_.size(); }
  Key leaf_key(std::size_t i) const { return key_[i]; }
  int leaf_level(std::size_t i) const { return level_[i]; }
  /// Position of leaf i's first point in `points_in_order()`.
  std::size_t leaf_first(std::size_t i) const { return first_[i]; }
  std::size_t leaf_size(std::size_t i) const { return first_[i + 1] - first_[i]; }
  /// The input indices of the points in leaf i, increasing.
  std::span<const PointId> leaf_points(std::size_t i) const {
    return {order_.data() + first_[i], order_.data() + first_[i + 1]};
  }
  /// All input indices, leaf by leaf in Morton order.
  std::span<const PointId> points_in_order() const { return order_; }
  /// Integer position of leaf i at its level: lo = origin + coord * side(level).
  Coord leaf_coord(std::size_t i) const;
  /// The closed box of leaf i's cell.
  Box<Dim> cell(std::size_t i) const;
  /// Deepest leaf level.
  int depth() const;

  // ---- queries ---------------------------------------------------------------------------
  /// The key (at key_level) of the cell holding p under the tie rule, or nothing when p is
  /// outside the closed root cube or not finite.
  std::optional<Key> key_of(const Point& p) const;
  /// The leaf whose key range holds `key` (< 2^(Dim q)). O(log leaves).
  std::size_t locate_key(Key key) const;
  /// The leaf whose cell holds p under the tie rule (the pointer tree's `locate`), or kNoLeaf
  /// when p is outside the root or not finite. O(log leaves).
  std::size_t locate(const Point& p) const;

 private:
  struct Builder;
  Point origin_{};
  double side_ = 0;
  std::uint32_t capacity_ = 1;
  int max_depth_ = 0;
  UninitialisedVector<Key> key_;              ///< per leaf: anchor key
  UninitialisedVector<std::uint8_t> level_;   ///< per leaf: level
  UninitialisedVector<std::uint32_t> first_;  ///< per leaf + 1: offset into order_
  UninitialisedVector<PointId> order_;        ///< point ids, leaf by leaf

  friend struct LinearOrthtreeTestAccess;  // tests corrupt trees to show the validator fails
  friend struct LinearBalanceAccess;       // linear_balance.cpp writes the balanced tree
};

using LinearQuadtree = LinearOrthtree<2>;
using LinearOctree = LinearOrthtree<3>;

extern template class LinearOrthtree<2>;
extern template class LinearOrthtree<3>;

}  // namespace treemesh::tree
