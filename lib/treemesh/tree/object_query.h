#pragma once
/// @file object_query.h
/// Queries on the object trees (ObjectOrthtree with any storage rule, LooseOrthtree), each
/// filling QueryStats (nodes tested, entries tested, objects returned):
///
///   query          answer                                               node pruning
///   box_query      objects whose bounding box meets a closed box        node box meets it
///   segment_query  objects whose bounding box meets a segment           Liang-Barsky
///   first_hit      the object a caller's exact test hits first along    by entry parameter t
///                  a segment, with its parameter t in [0, 1]
///   nearest        the object nearest to a point under a caller's       best first by box
///                  distance (default: the bounding box distance)        distance
///   frustum_cull   the seed's Node::Render: NOT prunes a subtree, a     FULLY subtrees taken
///                  node below a FULLY visible parent is not tested;     without tests
///                  returns the objects of visited nodes (candidates),
///                  optionally each tested against the frustum
///
/// A node's box is its plain cell (ObjectOrthtree) or loose cell (LooseOrthtree); each holds
/// the part of every stored entry that matters (smallest_cell and loose: the whole object;
/// every_leaf and split: the object's part in the cell, and an object meeting a region meets
/// it inside some leaf it is stored in), so pruning never loses an answer. Trees whose objects
/// have several entries (every_leaf, split) report each object once (sorted, deduplicated).
///
/// The tree interface used: root(), node_box(n), for_each_child(n, f), for_each_entry(n, f(id,
/// stored box)), object_box(id), multi_entry(), objects_inside_nodes().

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <functional>
#include <utility>
#include <vector>

#include "treemesh/core/segment_box.h"
#include "treemesh/tree/frustum.h"
#include "treemesh/tree/object_bounds.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

namespace detail {
inline void dedupe(std::vector<ObjectId>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

/// Entry parameter of segment a -> e into box b (Liang-Barsky), or +inf when they miss.
template <int Dim>
double segment_entry(const Vec<Dim>& a, const Vec<Dim>& e, const Box<Dim>& b) {
  double t0 = 0, t1 = 1;
  for (int ax = 0; ax < Dim; ++ax) {
    const double d = e[ax] - a[ax];
    if (d == 0) {
      if (a[ax] < b.lo[ax] || a[ax] > b.hi[ax]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.lo[ax] - a[ax]) / d, tb = (b.hi[ax] - a[ax]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

/// A min-heap of (key, node) for the best-first queries, one buffer per thread (cleared on
/// use), so that a query allocates nothing once the buffer has grown.
class MinHeap {
 public:
  using Item = std::pair<double, NodeId>;
  static MinHeap& local() {
    thread_local MinHeap h;
    h.items_.clear();
    return h;
  }
  bool empty() const { return items_.empty(); }
  void push(const Item& x) {
    items_.push_back(x);
    std::push_heap(items_.begin(), items_.end(), std::greater<Item>());
  }
  Item pop() {
    std::pop_heap(items_.begin(), items_.end(), std::greater<Item>());
    const Item x = items_.back();
    items_.pop_back();
    return x;
  }

 private:
  std::vector<Item> items_;
};

/// Depth-first walk over the nodes whose box passes `node_ok`, calling on_entry(id, box) for
/// every entry of a passed node. Counts node tests.
template <class Tree, class NodeOk, class OnEntry>
void walk(const Tree& t, NodeOk&& node_ok, OnEntry&& on_entry, QueryStats& st) {
  std::vector<NodeId> stack{t.root()};
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    ++st.nodes_tested;
    if (!node_ok(t.node_box(n))) continue;
    t.for_each_entry(n, on_entry);
    t.for_each_child(n, [&](NodeId c) { stack.push_back(c); });
  }
}
}  // namespace detail

/// Objects whose bounding box meets the closed box q (for split: whose piece meets it, the
/// same set). Each object once, in no particular order (sorted for multi-entry trees).
template <class Tree>
std::vector<ObjectId> box_query(const Tree& t, const Box<Tree::kDim>& q,
                                QueryStats* stats = nullptr) {
  QueryStats st;
  std::vector<ObjectId> out;
  detail::walk(
      t, [&](const Box<Tree::kDim>& b) { return b.intersects(q); },
      [&](ObjectId id, const Box<Tree::kDim>& b) {
        ++st.objects_tested;
        if (b.intersects(q)) out.push_back(id);
      },
      st);
  if (t.multi_entry()) detail::dedupe(out);
  st.objects_returned = out.size();
  if (stats) *stats = st;
  return out;
}

/// Objects whose bounding box meets the segment a -> e (a ray: pass a far end point).
template <class Tree>
std::vector<ObjectId> segment_query(const Tree& t, const Vec<Tree::kDim>& a,
                                    const Vec<Tree::kDim>& e, QueryStats* stats = nullptr) {
  constexpr int D = Tree::kDim;
  QueryStats st;
  std::vector<ObjectId> out;
  detail::walk(
      t, [&](const Box<D>& b) { return segment_meets_box<D>(a, e, b); },
      [&](ObjectId id, const Box<D>& b) {
        ++st.objects_tested;
        if (segment_meets_box<D>(a, e, b)) out.push_back(id);
      },
      st);
  if (t.multi_entry()) detail::dedupe(out);
  st.objects_returned = out.size();
  if (stats) *stats = st;
  return out;
}

namespace detail {
/// The best-first loop of first_hit and nearest: nodes by increasing key(node box) (a lower
/// bound of exact() over the node's objects; +inf = not met), entries whose key exceeds the
/// best so far skipped, exact(id) -> std::optional<double> the object's own value; ties go to
/// the smaller id. Returns {kNoObject, +inf} when nothing qualifies.
template <class Tree, class Key, class Exact>
std::pair<ObjectId, double> best_first(const Tree& t, Key&& key, Exact&& exact, QueryStats& st) {
  constexpr int D = Tree::kDim;
  double best = std::numeric_limits<double>::infinity();
  ObjectId best_id = kNoObject;
  MinHeap& heap = MinHeap::local();
  ++st.nodes_tested;
  const double k_root = key(t.node_box(t.root()));
  if (std::isfinite(k_root)) heap.push({k_root, t.root()});
  while (!heap.empty()) {
    const auto [kn, n] = heap.pop();
    if (kn > best) break;
    t.for_each_entry(n, [&](ObjectId id, const Box<D>& b) {
      ++st.objects_tested;
      const double ke = key(b);
      if (!std::isfinite(ke) || ke > best) return;
      if (const std::optional<double> v = exact(id); v && (*v < best || (*v == best && id < best_id))) {
        best = *v;
        best_id = id;
      }
    });
    t.for_each_child(n, [&](NodeId c) {
      ++st.nodes_tested;
      const double kc = key(t.node_box(c));
      if (std::isfinite(kc) && kc <= best) heap.push({kc, c});
    });
  }
  st.objects_returned = best_id == kNoObject ? 0 : 1;
  return {best_id, best};
}
}  // namespace detail

/// The first object along a -> e that `hit(id) -> std::optional<double>` (the caller's exact
/// test, returning the parameter t in [0, 1] of its first crossing) reports, and its t; nodes
/// and entries whose box the segment enters after the best t so far are skipped, children are
/// visited nearest first. std::nullopt when nothing is hit.
template <class Tree, class Hit>
std::optional<std::pair<ObjectId, double>> first_hit(const Tree& t, const Vec<Tree::kDim>& a,
                                                     const Vec<Tree::kDim>& e, Hit&& hit,
                                                     QueryStats* stats = nullptr) {
  constexpr int D = Tree::kDim;
  QueryStats st;
  const auto r = detail::best_first(
      t, [&](const Box<D>& b) { return detail::segment_entry<D>(a, e, b); }, hit, st);
  if (stats) *stats = st;
  if (r.first == kNoObject) return std::nullopt;
  return r;
}

/// The object nearest to p: minimises dist2(id) (the caller's squared distance from p to the
/// object; must be >= the squared distance from p to the object's stored boxes), ties to the
/// smaller id. Returns {kNoObject, +inf} for an empty tree. Best-first over node boxes.
template <class Tree, class Dist2>
std::pair<ObjectId, double> nearest(const Tree& t, const Vec<Tree::kDim>& p, Dist2&& dist2,
                                    QueryStats* stats = nullptr) {
  constexpr int D = Tree::kDim;
  QueryStats st;
  const auto r = detail::best_first(
      t, [&](const Box<D>& b) { return b.squared_distance(p); },
      [&](ObjectId id) { return std::optional<double>(dist2(id)); }, st);
  if (stats) *stats = st;
  return r;
}

/// nearest() under the bounding box distance.
template <class Tree>
std::pair<ObjectId, double> nearest_box(const Tree& t, const Vec<Tree::kDim>& p,
                                        QueryStats* stats = nullptr) {
  return nearest(t, p, [&](ObjectId id) { return t.object_box(id).squared_distance(p); }, stats);
}

/// Options of `frustum_cull`.
struct FrustumCullParams {
  /// Test each candidate's bounding box against the frustum and drop the NOT visible ones
  /// (default true). False: return every object of a visited node (the lecture's "render the
  /// node's object list"; the candidates of the GPG 4.11 experiment), each with the visibility
  /// of its node.
  bool test_objects = true;
};

struct CulledObject {
  ObjectId id = kNoObject;
  Visibility visibility = Visibility::partly;
};

/// The seed's frustum culling (Node::Render). With test_objects the answer is exactly the
/// objects whose bounding box is not NOT visible, with their box's visibility (an object in a
/// FULLY visible node of a tree whose nodes hold whole objects is FULLY visible untested).
/// Sorted by id for multi-entry trees.
template <class Tree>
std::vector<CulledObject> frustum_cull(const Tree& t, const Frustum<Tree::kDim>& f,
                                       const FrustumCullParams& params = {},
                                       QueryStats* stats = nullptr) {
  constexpr int D = Tree::kDim;
  QueryStats st;
  std::vector<CulledObject> out;
  std::vector<std::pair<NodeId, Visibility>> stack{{t.root(), Visibility::partly}};
  const bool whole = t.objects_inside_nodes();
  while (!stack.empty()) {
    auto [n, v] = stack.back();
    stack.pop_back();
    if (v != Visibility::fully) {
      ++st.nodes_tested;
      v = f.classify(t.node_box(n));
      if (v == Visibility::not_visible) continue;
    }
    t.for_each_entry(n, [&](ObjectId id, const Box<D>& b) {
      if (!params.test_objects) {
        out.push_back({id, v});
        return;
      }
      if (v == Visibility::fully && whole) {
        out.push_back({id, Visibility::fully});
        return;
      }
      ++st.objects_tested;
      if (!whole && f.classify(b) == Visibility::not_visible) return;  // piece culled
      const Visibility ov = f.classify(t.object_box(id));
      if (ov != Visibility::not_visible) out.push_back({id, ov});
    });
    t.for_each_child(n, [&](NodeId c) { stack.push_back({c, v}); });
  }
  if (t.multi_entry()) {
    std::sort(out.begin(), out.end(), [](const CulledObject& x, const CulledObject& y) {
      return x.id < y.id || (x.id == y.id && x.visibility > y.visibility);
    });
    out.erase(std::unique(out.begin(), out.end(),
                          [](const CulledObject& x, const CulledObject& y) { return x.id == y.id; }),
              out.end());
  }
  st.objects_returned = out.size();
  if (stats) *stats = st;
  return out;
}

}  // namespace treemesh::tree
