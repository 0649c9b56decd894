#pragma once
// Brute-force oracles for the tree tests: they use only node levels and integer coordinates.

#include <optional>
#include <vector>

#include "treemesh/tree/direction.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::testing {

template <int Dim>
std::vector<tree::NodeId> all_nodes(const tree::Orthtree<Dim>& t) {
  std::vector<tree::NodeId> out, stack{t.root()};
  while (!stack.empty()) {
    auto n = stack.back();
    stack.pop_back();
    out.push_back(n);
    if (!t.is_leaf(n))
      for (int s = 0; s < tree::Orthtree<Dim>::kChildren; ++s) stack.push_back(t.child(n, s));
  }
  return out;
}

/// The deepest node no deeper than v whose cell contains v's cell translated by delta.
template <int Dim>
std::optional<tree::NodeId> brute_neighbour(const tree::Orthtree<Dim>& t,
                                            const std::vector<tree::NodeId>& nodes,
                                            tree::NodeId v, const tree::Direction<Dim>& d) {
  const auto& nv = t.node(v);
  const int lv = nv.level;
  std::array<long long, Dim> r;
  for (int a = 0; a < Dim; ++a) {
    r[a] = static_cast<long long>(nv.coord[a]) + d[a];
    if (r[a] < 0 || r[a] >= (1ll << lv)) return std::nullopt;
  }
  std::optional<tree::NodeId> best;
  int best_level = -1;
  for (auto u : nodes) {
    const auto& nu = t.node(u);
    if (nu.level > lv || nu.level <= best_level) continue;
    bool contains = true;
    for (int a = 0; a < Dim; ++a)
      contains = contains && (static_cast<unsigned long long>(r[a]) >> (lv - nu.level)) == nu.coord[a];
    if (contains) {
      best = u;
      best_level = nu.level;
    }
  }
  return best;
}

/// Balance by brute force over all pairs of leaves: two leaves whose closed cells touch with a
/// contact of co-dimension <= max_codim must differ by at most one level.
template <int Dim>
bool brute_is_balanced(const tree::Orthtree<Dim>& t, tree::BalanceKind kind) {
  const int max_codim = tree::max_codimension<Dim>(kind);
  std::vector<tree::NodeId> leaves;
  t.for_each_leaf([&](tree::NodeId n) { leaves.push_back(n); });
  const int D = t.depth();
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    for (std::size_t j = i + 1; j < leaves.size(); ++j) {
      const auto& A = t.node(leaves[i]);
      const auto& B = t.node(leaves[j]);
      if (std::abs(int(A.level) - int(B.level)) < 2) continue;
      int codim = 0;
      bool touch = true;
      for (int a = 0; a < Dim; ++a) {
        const unsigned long long alo = A.coord[a] << (D - A.level), ahi = (A.coord[a] + 1) << (D - A.level);
        const unsigned long long blo = B.coord[a] << (D - B.level), bhi = (B.coord[a] + 1) << (D - B.level);
        if (ahi < blo || bhi < alo) touch = false;
        else if (ahi == blo || bhi == alo) ++codim;
      }
      if (touch && codim >= 1 && codim <= max_codim) return false;
    }
  }
  return true;
}

}  // namespace treemesh::testing
