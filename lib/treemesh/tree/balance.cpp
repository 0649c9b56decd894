// BalanceQuadtree of the seed lecture, dimension-generic (see balance.h).
#include "treemesh/tree/balance.h"

#include <vector>

#include "treemesh/tree/neighbour.h"

namespace treemesh::tree {

namespace {

template <int Dim>
struct Contact {
  Direction<Dim> delta;
  int mask;  // axes where delta != 0
  int want;  // on those axes, the bits of the neighbour's children that touch the cell
};

template <int Dim>
std::vector<Contact<Dim>> contacts(BalanceKind kind) {
  std::vector<Contact<Dim>> out;
  for (const auto& d : directions<Dim>(kind)) {
    Contact<Dim> c{d, 0, 0};
    for (int a = 0; a < Dim; ++a) {
      if (d[a] == 0) continue;
      c.mask |= 1 << a;
      if (d[a] < 0) c.want |= 1 << a;  // neighbour below: its high-side children touch us
    }
    out.push_back(c);
  }
  return out;
}

template <int Dim>
bool must_split(const Orthtree<Dim>& t, NodeId v, const std::vector<Contact<Dim>>& cs) {
  const int level = t.node(v).level;
  for (const auto& c : cs) {
    const auto mu = neighbour<Dim>(t, v, c.delta);
    if (!mu || t.is_leaf(*mu) || t.node(*mu).level != level) continue;
    for (int s = 0; s < Orthtree<Dim>::kChildren; ++s)
      if ((s & c.mask) == c.want && !t.is_leaf(t.child(*mu, s))) return true;
  }
  return false;
}

template <int Dim>
void balance_ripple(Orthtree<Dim>& t, const BalanceParams& params, BalanceStats& st) {
  const auto cs = contacts<Dim>(params.kind);
  // Internal nodes by level, found by a scan of the node storage (free blocks are leaves).
  std::vector<std::vector<NodeId>> by_level(t.depth() + 1);
  for (NodeId n = 0; n < t.node_capacity(); ++n) {
    const auto& nd = t.node(n);
    if (!nd.is_leaf() && nd.level > 0) by_level[nd.level].push_back(n);
  }
  std::uint64_t processed = 0;
  for (int j = static_cast<int>(by_level.size()) - 1; j >= 1; --j) {
    // New internal nodes are created only at levels below j, so this list is stable.
    for (std::size_t idx = 0; idx < by_level[j].size(); ++idx) {
      const NodeId p = by_level[j][idx];
      if (params.progress && (++processed & 0xfffff) == 0)
        params.progress({"balance", processed, 0});
      for (const auto& c : cs) {
        auto mu = neighbour<Dim>(t, p, c.delta);
        if (!mu) continue;
        NodeId m = *mu;
        while (t.node(m).level < j) {  // m is the leaf holding p's neighbour region: split it
          const NodeId first = t.split(m);
          ++st.splits;
          const int lm = t.node(m).level;
          by_level[lm].push_back(m);
          const auto& pc = t.node(p).coord;
          int slot = 0;
          for (int a = 0; a < Dim; ++a) {
            const std::uint64_t r = pc[a] + static_cast<std::int64_t>(c.delta[a]);
            slot |= int((r >> (j - lm - 1)) & 1) << a;
          }
          m = first + NodeId(slot);
        }
      }
    }
  }
}

template <int Dim>
void balance_worklist(Orthtree<Dim>& t, const BalanceParams& params, BalanceStats& st) {
  const auto cs = contacts<Dim>(params.kind);
  std::vector<NodeId> list;
  t.for_each_leaf([&](NodeId n) { list.push_back(n); });
  std::size_t processed = 0;
  while (!list.empty()) {
    const NodeId v = list.back();
    list.pop_back();
    if (params.progress && (++processed & 0xfffff) == 0)
      params.progress({"balance", processed, 0});
    if (!t.is_leaf(v) || !must_split(t, v, cs)) continue;
    const NodeId c = t.split(v);
    ++st.splits;
    for (int s = 0; s < Orthtree<Dim>::kChildren; ++s) list.push_back(c + s);
    const int level = t.node(v).level;
    for (const auto& ct : cs) {
      const auto mu = neighbour<Dim>(t, v, ct.delta);
      if (mu && t.is_leaf(*mu) && t.node(*mu).level < level) list.push_back(*mu);
    }
  }
}

}  // namespace

template <int Dim>
BalanceStats balance(Orthtree<Dim>& t, const BalanceParams& params) {
  BalanceStats st;
  st.nodes_before = t.node_count();
  if (t.root() == kNoNode) return st;
  if (params.algorithm == BalanceAlgorithm::ripple)
    balance_ripple(t, params, st);
  else
    balance_worklist(t, params, st);
  st.nodes_after = t.node_count();
  return st;
}

template BalanceStats balance<2>(Orthtree<2>&, const BalanceParams&);
template BalanceStats balance<3>(Orthtree<3>&, const BalanceParams&);

}  // namespace treemesh::tree
