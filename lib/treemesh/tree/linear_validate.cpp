// Validators of the linear tree: the leaf invariants from integer keys and double comparisons
// only (no quantiser, no radix pass), and the leaf-by-leaf comparison with the pointer tree.
#include "treemesh/tree/linear_validate.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "treemesh/core/format.h"

namespace treemesh::tree {

namespace {

Validation fail(std::string message) { return {false, std::move(message)}; }

std::string leaf_name(std::size_t i, int level) {
  return "leaf " + std::to_string(i) + " (level " + std::to_string(level) + ")";
}

// Leaves [b, e) whose anchors lie in [lo, hi): the cell (lo, hi) holds the points of these.
template <int Dim>
std::size_t points_in_key_range(const LinearOrthtree<Dim>& t, std::uint64_t lo, std::uint64_t hi,
                                const std::vector<std::uint64_t>& keys) {
  const auto b = std::lower_bound(keys.begin(), keys.end(), lo) - keys.begin();
  const auto e = std::lower_bound(keys.begin(), keys.end(), hi) - keys.begin();
  if (b == e) return 0;
  return t.leaf_first(static_cast<std::size_t>(e - 1)) +
         t.leaf_size(static_cast<std::size_t>(e - 1)) - t.leaf_first(static_cast<std::size_t>(b));
}

// The partition of the key space [0, 2^(Dim q)) into aligned leaf ranges.
template <int Dim>
Validation check_partition(const LinearOrthtree<Dim>& t) {
  const int q = t.key_level();
  std::uint64_t next = 0;
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    const int l = t.leaf_level(i);
    if (l < 0 || l > t.max_depth())
      return fail(leaf_name(i, l) + " is outside the levels 0.." + std::to_string(t.max_depth()));
    const std::uint64_t size = std::uint64_t(1) << (Dim * (q - l));
    if (t.leaf_key(i) != next)
      return fail(leaf_name(i, l) + " starts at key " + std::to_string(t.leaf_key(i)) +
                  ", the previous leaf ends at " + std::to_string(next) +
                  " (leaves must tile the root in Morton order)");
    if (t.leaf_key(i) % size != 0)
      return fail(leaf_name(i, l) + " has the unaligned anchor key " +
                  std::to_string(t.leaf_key(i)));
    next += size;
  }
  if (next != std::uint64_t(1) << (Dim * q))
    return fail("the leaves end at key " + std::to_string(next) + ", before the root's end");
  return {};
}

template <int Dim>
bool holds(const LinearOrthtree<Dim>& t, std::size_t leaf, const Vec<Dim>& p) {
  const Box<Dim> b = t.cell(leaf);
  const auto c = t.leaf_coord(leaf);
  for (int a = 0; a < Dim; ++a) {
    const bool low_ok = c[a] == 0 ? p[a] >= b.lo[a] : p[a] > b.lo[a];
    if (!low_ok || !(p[a] <= b.hi[a])) return false;
  }
  return true;
}

}  // namespace

template <int Dim>
Validation is_valid(const LinearOrthtree<Dim>& t, std::span<const Vec<Dim>> points) {
  if (t.leaf_count() == 0) return fail("the tree has no leaves");
  if (t.size() != points.size())
    return fail("the tree lists " + std::to_string(t.size()) + " points, the input has " +
                std::to_string(points.size()));
  if (Validation v = check_partition(t); !v) return v;
  std::vector<std::uint64_t> keys(t.leaf_count());
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = t.leaf_key(i);
  std::vector<bool> seen(points.size(), false);
  std::size_t listed = 0;
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    const int l = t.leaf_level(i);
    if (i > 0 && t.leaf_first(i) != t.leaf_first(i - 1) + t.leaf_size(i - 1))
      return fail(leaf_name(i, l) + ": its points do not follow the previous leaf's");
    for (const auto id : t.leaf_points(i)) {
      if (id >= points.size() || seen[id])
        return fail(leaf_name(i, l) + " lists point " + std::to_string(id) +
                    (id >= points.size() ? ", which does not exist" : " a second time"));
      seen[id] = true;
      ++listed;
      if (!holds<Dim>(t, i, points[id]))
        return fail("point " + std::to_string(id) + " at " + treemesh::to_string<Dim>(points[id]) +
                    " is not in the cell of " + leaf_name(i, l));
    }
    if (t.leaf_size(i) > t.capacity() && l < t.max_depth())
      return fail(leaf_name(i, l) + " holds " + std::to_string(t.leaf_size(i)) +
                  " points, more than the capacity " + std::to_string(t.capacity()));
    if (l > 0) {
      const std::uint64_t size = std::uint64_t(1) << (Dim * (t.key_level() - l + 1));
      const std::uint64_t lo = t.leaf_key(i) / size * size;
      if (points_in_key_range(t, lo, lo + size, keys) <= t.capacity())
        return fail(leaf_name(i, l) + ": its parent holds at most " + std::to_string(t.capacity()) +
                    " points and should not have split");
    }
  }
  if (listed != points.size())
    return fail(std::to_string(points.size() - listed) + " points are in no leaf");
  return {};
}

template <int Dim>
Validation same_leaves(const LinearOrthtree<Dim>& linear, const Orthtree<Dim>& tree) {
  if (linear.origin() != tree.origin() || linear.side() != tree.side())
    return fail("the root cubes differ: " + treemesh::to_string<Dim>(linear.origin()) + " side " +
                treemesh::to_string<1>({linear.side()}) + " against " +
                treemesh::to_string<Dim>(tree.origin()) + " side " +
                treemesh::to_string<1>({tree.side()}));
  if (linear.capacity() != tree.capacity() || linear.max_depth() != tree.max_depth())
    return fail("the parameters differ: capacity " + std::to_string(linear.capacity()) + " / " +
                std::to_string(tree.capacity()) + ", max_depth " +
                std::to_string(linear.max_depth()) + " / " + std::to_string(tree.max_depth()));
  std::size_t i = 0;
  Validation result;
  std::vector<PointId> a, b;
  tree.for_each_leaf([&](NodeId n) {
    if (!result) return;
    if (i >= linear.leaf_count()) {
      result = fail("the pointer tree has more leaves than the linear tree's " +
                    std::to_string(linear.leaf_count()));
      return;
    }
    const auto& node = tree.node(n);
    if (node.level != linear.leaf_level(i) || node.coord != linear.leaf_coord(i)) {
      result = fail(leaf_name(i, linear.leaf_level(i)) +
                    " of the linear tree is not the "
                    "pointer tree's leaf " +
                    std::to_string(n) + " (level " + std::to_string(node.level) + ")");
      return;
    }
    a.assign(linear.leaf_points(i).begin(), linear.leaf_points(i).end());
    b.clear();
    tree.for_each_point(n, [&](PointId p) { b.push_back(p); });
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b)
      result = fail(leaf_name(i, linear.leaf_level(i)) +
                    " holds other points than the pointer "
                    "tree's leaf " +
                    std::to_string(n));
    ++i;
  });
  if (result && i != linear.leaf_count())
    return fail("the linear tree has " + std::to_string(linear.leaf_count()) +
                " leaves, the pointer tree " + std::to_string(i));
  return result;
}

namespace {

// The Morton key of the integer cell c at the key level q (bit j of c[a] to bit Dim j + a), bit
// by bit.
template <int Dim>
std::uint64_t morton_key(const std::array<std::uint64_t, Dim>& c, int q) {
  std::uint64_t k = 0;
  for (int j = 0; j < q; ++j)
    for (int a = 0; a < Dim; ++a) k |= ((c[a] >> j) & 1) << (Dim * j + a);
  return k;
}

template <int Dim>
std::string direction_name(const Direction<Dim>& d) {
  std::string s = "(";
  for (int a = 0; a < Dim; ++a) s += (a ? ", " : "") + std::to_string(int(d[a]));
  return s + ")";
}

}  // namespace

template <int Dim>
Validation is_balanced(const LinearOrthtree<Dim>& t, BalanceKind kind) {
  if (t.leaf_count() == 0) return fail("the tree has no leaves");
  if (Validation v = check_partition(t); !v) return v;
  const int q = t.key_level();
  std::vector<std::uint64_t> keys(t.leaf_count());
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = t.leaf_key(i);
  const auto dirs = directions<Dim>(max_codimension<Dim>(kind));
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    const int l = t.leaf_level(i);
    if (l < 2) continue;  // no leaf is two levels coarser than level 0 or 1
    const auto c = t.leaf_coord(i);
    for (const auto& d : dirs) {
      std::array<std::uint64_t, Dim> at;  // the neighbour's lowest corner at the key level
      bool inside = true;
      for (int a = 0; a < Dim; ++a) {
        const std::int64_t x = static_cast<std::int64_t>(c[a]) + d[a];
        inside = inside && x >= 0 && x < (std::int64_t(1) << l);
        at[a] = static_cast<std::uint64_t>(x) << (q - l);
      }
      if (!inside) continue;
      const auto j = static_cast<std::size_t>(
          std::upper_bound(keys.begin(), keys.end(), morton_key<Dim>(at, q)) - keys.begin() - 1);
      if (t.leaf_level(j) < l - 1)
        return fail(leaf_name(i, l) + " touches " + leaf_name(j, t.leaf_level(j)) +
                    " in the direction " + direction_name<Dim>(d) +
                    ": levels differ by more than one");
    }
  }
  return {};
}

template TREEMESH_API Validation is_valid<2>(const LinearOrthtree<2>&, std::span<const Vec<2>>);
template TREEMESH_API Validation is_valid<3>(const LinearOrthtree<3>&, std::span<const Vec<3>>);
template TREEMESH_API Validation same_leaves(const LinearOrthtree<2>&, const Orthtree<2>&);
template TREEMESH_API Validation same_leaves(const LinearOrthtree<3>&, const Orthtree<3>&);
template TREEMESH_API Validation is_balanced(const LinearOrthtree<2>&, BalanceKind);
template TREEMESH_API Validation is_balanced(const LinearOrthtree<3>&, BalanceKind);

}  // namespace treemesh::tree
