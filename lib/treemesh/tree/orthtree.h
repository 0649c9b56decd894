#pragma once
/// @file orthtree.h
/// The point quadtree/octree of the lecture (seed: "Quadtrees für Punktmengen"; de Berg et al.,
/// Computational Geometry, ch. 14), one dimension-generic class for Dim = 2 and 3.
///
/// Cells and the tie rule
/// ----------------------
/// The root is a cube of side S = 2^e whose lower corner O lies on the grid of spacing S / 2^j for
/// the smallest j (usually 0 or 1) that lets it cover the points, so every split plane
/// O + i * S / 2^d down to `max_depth` is an exact double (checked: `max_representable_depth`). A point p
/// goes to the low child on axis a when p[a] <= mid[a] (the lecture's rule: `p_x <= x_mid` goes
/// west). Hence a cell at depth d with integer position i on axis a covers the half-open interval
/// (O + i h, O + (i + 1) h], h = S / 2^d, closed at the bottom when i == 0 (the root's lower face).
///
/// Child numbering (slot): bit a of the slot is 1 when the child is on the high side of axis a.
///
///   2D (y up)          slot  x  y  lecture    3D: slot = x + 2 y + 4 z
///   +-----+-----+       0    0  0  SW          (the lecture's Child[zc][yc][xc])
///   |  2  |  3  |       1    1  0  SE          slot 0..3 bottom layer (z low),
///   | NW  | NE  |       2    0  1  NW          slot 4..7 top layer (z high),
///   +-----+-----+       3    1  1  NE          each layer numbered like 2D.
///   |  0  |  1  |
///   | SW  | SE  |
///   +-----+-----+
///
/// Storage
/// -------
/// Nodes live in one vector and refer to each other by 32-bit index; the 2^Dim children of a node
/// are contiguous (`first_child + slot`), and freed child blocks are reused. Points are kept in
/// the tree's point array by stable id (the input order; inserts append); each leaf holds a
/// singly linked list of its point ids, so no node owns heap memory.
///
/// Invariants (checked by `is_valid`, validate.h): every live point lies in its leaf's cell; a
/// leaf holds at most `capacity` points unless it is at `max_depth`; the leaves partition the root.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/progress.h"
#include "treemesh/core/segmented_vector.h"
#include "treemesh/core/vec.h"

namespace treemesh::tree {

using NodeId = std::uint32_t;
using PointId = std::uint32_t;
inline constexpr NodeId kNoNode = 0xffffffffu;
inline constexpr PointId kNoPoint = 0xffffffffu;

/// Parameters of `Orthtree::build`. Every field has a documented default.
struct OrthtreeParams {
  /// Bucket capacity k >= 1: a leaf holds at most k points (unless at max_depth). Default 1,
  /// de Berg's definition and what the meshers use (every input point in a cell of its own).
  std::uint32_t capacity = 1;
  /// Maximum depth D >= 0 of a leaf. Default 32. Must be representable: below the depth that
  /// `max_representable_depth` reports, split planes stop being exact doubles.
  int max_depth = 32;
  /// Optional progress callback (stage "tree").
  ProgressFn progress;
};

template <int Dim>
class TREEMESH_API Orthtree {
  static_assert(Dim == 2 || Dim == 3, "Orthtree is instantiated for Dim = 2 and 3 only");

 public:
  static constexpr int kDim = Dim;
  static constexpr int kChildren = 1 << Dim;
  /// Hard limit of the integer cell coordinates (uint64 per axis).
  static constexpr int kCoordinateBits = 62;
  using Point = Vec<Dim>;
  using Coord = std::array<std::uint64_t, Dim>;

  struct Node {
    Coord coord{};                 ///< integer position at `level`: lo = O + coord * side(level)
    NodeId parent = kNoNode;       ///< kNoNode for the root
    NodeId first_child = kNoNode;  ///< kNoNode for a leaf; child `slot` is first_child + slot
    PointId first_point = kNoPoint;  ///< leaf only: head of the point list (next_point())
    std::uint32_t count = 0;       ///< points in the subtree (leaf: in the leaf)
    std::uint8_t level = 0;        ///< depth, root = 0
    std::uint8_t slot = 0;         ///< index among the parent's children
    bool is_leaf() const { return first_child == kNoNode; }
  };

  /// An empty tree (no root). Use `build`.
  Orthtree() = default;

  /// Builds the tree of `points` in a root cube computed from their bounding box (the smallest
  /// aligned power-of-two cube containing it). Time O((d+1) n), see docs/tree.md.
  /// @throws InputError for an empty set, a NaN/Inf coordinate (naming the point index), or
  ///         two or more points that are all identical; ParameterError for capacity 0, a negative
  ///         max_depth or one deeper than the root's coordinates can represent.
  static Orthtree build(std::span<const Point> points, const OrthtreeParams& params = {});

  /// As above, with a given root cube (lower corner `origin`, side `side`). `side` must be a power
  /// of two and max_depth representable for this cube (ParameterError otherwise); every point must
  /// lie in the closed cube (InputError naming the first that does not). The set may be empty.
  static Orthtree build(std::span<const Point> points, const Point& origin, double side,
                        const OrthtreeParams& params = {});

  /// The power-of-two root cube for a bounding box, origin on the coarsest fitting grid
  /// side / 2^j: {origin, side}. Side at most 4x the box's extent.
  static std::pair<Point, double> root_cube_for(const Box<Dim>& bbox);

  /// The deepest level whose split planes are exact doubles for this root cube (the origin a
  /// multiple of the cell side, every plane below 2^53 cell sides in magnitude), at most 62.
  static int max_representable_depth(const Point& origin, double side);

  // ---- structure -------------------------------------------------------------------------
  NodeId root() const { return nodes_.empty() ? kNoNode : 0; }
  const Node& node(NodeId n) const { return nodes_[n]; }
  bool is_leaf(NodeId n) const { return nodes_[n].is_leaf(); }
  NodeId child(NodeId n, int slot) const { return nodes_[n].first_child + NodeId(slot); }
  /// Number of node slots in storage, including freed blocks (see `node_count`).
  std::size_t node_capacity() const { return nodes_.size(); }
  /// Number of nodes in the tree (free blocks excluded).
  std::size_t node_count() const { return nodes_.size() - kChildren * free_blocks_.size(); }
  std::size_t leaf_count() const;
  /// Deepest leaf level.
  int depth() const;
  /// Calls f(NodeId) for every leaf, in depth-first (Morton) order.
  template <class F>
  void for_each_leaf(F&& f) const {
    if (nodes_.empty()) return;
    std::vector<NodeId> stack{0};
    while (!stack.empty()) {
      NodeId n = stack.back();
      stack.pop_back();
      if (nodes_[n].is_leaf()) {
        f(n);
      } else {
        for (int s = kChildren - 1; s >= 0; --s) stack.push_back(child(n, s));
      }
    }
  }

  // ---- geometry --------------------------------------------------------------------------
  const Point& origin() const { return origin_; }
  double side() const { return side_; }
  /// Side length of a cell at `level`.
  double side(int level) const;
  /// The closed box of a node's cell.
  Box<Dim> cell(NodeId n) const;
  /// The slot of the child of `n` that holds p under the tie rule (p inside n's cell).
  int child_slot(NodeId n, const Point& p) const;
  /// True when p is in the node's cell under the tie rule (half-open, closed at the root's low
  /// faces).
  bool cell_contains(NodeId n, const Point& p) const;
  /// The leaf whose cell holds p, or kNoNode when p is outside the root (or NaN).
  NodeId locate(const Point& p) const;

  // ---- points ----------------------------------------------------------------------------
  const OrthtreeParams& params() const { return params_; }
  std::uint32_t capacity() const { return params_.capacity; }
  int max_depth() const { return params_.max_depth; }
  /// Number of live points.
  std::size_t size() const { return size_; }
  /// Number of point ids ever issued (live or removed).
  std::size_t point_id_count() const { return points_.size(); }
  const Point& point(PointId i) const { return points_[i]; }
  bool is_live(PointId i) const { return i < points_.size() && link_[i].leaf != kNoNode; }
  /// The leaf holding point i (kNoNode when removed).
  NodeId leaf_of(PointId i) const { return link_[i].leaf; }
  /// Next point in the same leaf's list, or kNoPoint.
  PointId next_point(PointId i) const { return link_[i].next; }
  /// Calls f(PointId) for each point of leaf n.
  template <class F>
  void for_each_point(NodeId n, F&& f) const {
    for (PointId i = nodes_[n].first_point; i != kNoPoint; i = link_[i].next) f(i);
  }

  // ---- dynamic updates (the lecture: changes stay local) ---------------------------------
  /// Inserts p, splitting its leaf while it overflows (and is above max_depth). Returns the new
  /// point's id. O(d + k). @throws InputError when p is NaN/Inf or outside the root cube (the
  /// root never grows: build a new tree with a larger root).
  PointId insert(const Point& p);
  /// Removes point i; then, from its leaf upward, merges every node whose children are all
  /// leaves and whose subtree holds at most `capacity` points. O(d + k). Merging may break a
  /// previous balance: call balance() again if it is needed. @throws InputError for a removed or
  /// unknown id.
  void remove(PointId i);

  /// Splits leaf n into 2^Dim children and moves its points into them (used by balance()).
  /// Returns the first child. Precondition: n is a leaf above the representable depth.
  NodeId split(NodeId n);

 private:
  struct Item;
  void init_root(const Point& origin, double side, const OrthtreeParams& params);
  void build_points(std::span<const Point> points);
  NodeId alloc_children(NodeId parent);
  void free_children(NodeId parent);
  void merge(NodeId n);
  /// Index along axis a of the sub-cell (of 2^levels per axis) of cell (lo, h = sub side) that
  /// holds x under the tie rule; exact.
  static std::uint64_t sub_index(double x, double lo, double h, double inv_h, std::uint64_t n);

  Point origin_{};
  double side_ = 0;
  OrthtreeParams params_{};
  SegmentedVector<Node> nodes_;
  std::vector<NodeId> free_blocks_;
  std::vector<Point> points_;
  /// Per point id: the next point of the same leaf, and the leaf (kNoNode once removed). One
  /// array, so that placing a point touches one cache line.
  struct Link {
    PointId next = kNoPoint;
    NodeId leaf = kNoNode;
  };
  std::vector<Link> link_;
  std::size_t size_ = 0;

  friend struct OrthtreeBuilder;
  friend struct OrthtreeTestAccess;  // tests corrupt trees to show the validators can fail
};

using Quadtree = Orthtree<2>;
using Octree = Orthtree<3>;

extern template class Orthtree<2>;
extern template class Orthtree<3>;

}  // namespace treemesh::tree
