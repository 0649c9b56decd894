// Validators (see validate.h). Deliberately naive: they recompute from the definitions rather
// than reuse the construction, neighbour or balance code.
#include "treemesh/tree/validate.h"

#include <sstream>
#include <vector>

#include "treemesh/core/format.h"

namespace treemesh::tree {

namespace {

template <int Dim>
std::string describe(const Orthtree<Dim>& t, NodeId n) {
  std::ostringstream s;
  const auto b = t.cell(n);
  s << "node " << n << " (level " << int(t.node(n).level) << ", cell " << treemesh::to_string<Dim>(b.lo)
    << " - " << treemesh::to_string<Dim>(b.hi) << ")";
  return s.str();
}

Validation fail(std::string m) { return {false, std::move(m)}; }

}  // namespace

template <int Dim>
Validation is_valid(const Orthtree<Dim>& t) {
  using Tree = Orthtree<Dim>;
  if (t.root() == kNoNode) return fail("the tree has no root");
  const auto& r = t.node(0);
  if (r.level != 0 || r.parent != kNoNode) return fail("the root has a parent or a level");
  for (auto c : r.coord)
    if (c != 0) return fail("the root's coordinates are not zero");
  std::vector<char> seen(t.point_id_count(), 0);
  std::size_t live = 0;
  std::vector<NodeId> stack{0};
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    const auto& nd = t.node(n);
    if (nd.level > t.max_depth()) return fail(describe(t, n) + " is deeper than max_depth");
    if (!nd.is_leaf()) {
      if (nd.first_point != kNoPoint) return fail(describe(t, n) + " is internal but has points");
      std::uint64_t sum = 0;
      for (int s = 0; s < Tree::kChildren; ++s) {
        const NodeId c = t.child(n, s);
        if (c >= t.node_capacity()) return fail(describe(t, n) + " has a child out of storage");
        const auto& cd = t.node(c);
        if (cd.parent != n || cd.slot != s || cd.level != nd.level + 1)
          return fail(describe(t, n) + ": child " + std::to_string(s) +
                      " has wrong parent/slot/level");
        for (int a = 0; a < Dim; ++a)
          if (cd.coord[a] != 2 * nd.coord[a] + ((s >> a) & 1))
            return fail(describe(t, n) + ": child " + std::to_string(s) +
                        " is not the matching quadrant/octant");
        sum += cd.count;
        stack.push_back(c);
      }
      if (sum != nd.count) return fail(describe(t, n) + ": subtree count does not add up");
      continue;
    }
    std::uint64_t k = 0;
    for (PointId i = nd.first_point; i != kNoPoint; i = t.next_point(i)) {
      if (i >= seen.size()) return fail(describe(t, n) + " lists an unknown point id");
      if (seen[i]) return fail("point " + std::to_string(i) + " is listed twice");
      seen[i] = 1;
      ++k;
      if (t.leaf_of(i) != n)
        return fail("point " + std::to_string(i) + " is listed in " + describe(t, n) +
                    " but leaf_of says " + std::to_string(t.leaf_of(i)));
      if (!t.cell_contains(n, t.point(i)))
        return fail("point " + std::to_string(i) + " at " + treemesh::to_string<Dim>(t.point(i)) +
                    " is not in the cell of its " + describe(t, n));
    }
    if (k != nd.count) return fail(describe(t, n) + ": point count does not match its list");
    if (k > t.capacity() && nd.level < t.max_depth())
      return fail(describe(t, n) + " holds " + std::to_string(k) + " points, more than the " +
                  "capacity " + std::to_string(t.capacity()) + ", above max_depth");
    live += k;
  }
  if (live != t.size())
    return fail("the leaves hold " + std::to_string(live) + " points but the tree has " +
                std::to_string(t.size()));
  for (PointId i = 0; i < seen.size(); ++i)
    if (!seen[i] && t.is_live(i)) return fail("live point " + std::to_string(i) + " is in no leaf");
  return {};
}

template <int Dim>
Validation is_balanced(const Orthtree<Dim>& t, BalanceKind kind) {
  using Tree = Orthtree<Dim>;
  if (t.root() == kNoNode) return fail("the tree has no root");
  const auto dirs = directions<Dim>(kind);
  // The node at `level` with integer coordinates `c`, looked up from the root; kNoNode when a
  // leaf above that level covers the cell.
  auto find = [&](int level, const typename Tree::Coord& c) {
    NodeId m = t.root();
    for (int j = 0; j < level; ++j) {
      if (t.is_leaf(m)) return kNoNode;
      int slot = 0;
      for (int a = 0; a < Dim; ++a) slot |= int((c[a] >> (level - 1 - j)) & 1) << a;
      m = t.child(m, slot);
    }
    return m;
  };
  Validation result;
  t.for_each_leaf([&](NodeId n) {
    if (!result.ok) return;
    const auto& nd = t.node(n);
    const int l = nd.level;
    const std::uint64_t cells = std::uint64_t(1) << l;
    for (const auto& d : dirs) {
      typename Tree::Coord r;
      bool outside = false;
      int mask = 0, want = 0;
      for (int a = 0; a < Dim; ++a) {
        if (d[a] != 0) mask |= 1 << a;
        if (d[a] < 0) want |= 1 << a;
        if ((d[a] < 0 && nd.coord[a] == 0) || (d[a] > 0 && nd.coord[a] + 1 >= cells))
          outside = true;
        r[a] = nd.coord[a] + static_cast<std::uint64_t>(static_cast<std::int64_t>(d[a]));
      }
      if (outside) continue;
      // The same-size cell across d; its children on n's side must be leaves, i.e. no cell two
      // levels smaller than n touches it.
      const NodeId m = find(l, r);
      if (m == kNoNode || t.is_leaf(m)) continue;
      for (int s = 0; s < Tree::kChildren; ++s) {
        if ((s & mask) != want || t.is_leaf(t.child(m, s))) continue;
        std::ostringstream msg;
        msg << "not " << to_string(kind) << "-balanced: leaf " << describe(t, n)
            << " touches cells of level >= " << l + 2 << " in direction (";
        for (int a = 0; a < Dim; ++a) msg << (a ? "," : "") << int(d[a]);
        msg << ")";
        result = fail(msg.str());
        return;
      }
    }
  });
  return result;
}

template Validation is_valid<2>(const Orthtree<2>&);
template Validation is_valid<3>(const Orthtree<3>&);
template Validation is_balanced<2>(const Orthtree<2>&, BalanceKind);
template Validation is_balanced<3>(const Orthtree<3>&, BalanceKind);

}  // namespace treemesh::tree
