// A rank's piece of the lattice (local_lattice.h): a serial octree of own + halo leaves,
// graded_bcc_lattice on it, the tets put into serial order.
#include "treemesh/distributed/local_lattice.h"

#include <p8est.h>

#include <algorithm>
#include <unordered_map>

#include "treemesh/core/error.h"
#include "treemesh/tree/balance.h"

namespace treemesh::distributed {

namespace {

struct TrueLeaf {
  std::int64_t global_index;
  int rank, layer;
  bool exact = true;  ///< every leaf touching it is a true leaf
};

/// Splits the root down to leaf k and returns its node.
tree::NodeId insert_leaf(tree::Octree& t, const LeafKey& k) {
  tree::NodeId n = t.root();
  for (int level = 0; level < k.level; ++level) {
    if (t.is_leaf(n)) t.split(n);
    const int shift = P8EST_MAXLEVEL - level - 1;
    const int slot = ((k.x >> shift) & 1) | ((k.y >> shift) & 1) << 1 | ((k.z >> shift) & 1) << 2;
    n = t.child(n, slot);
  }
  if (!t.is_leaf(n)) throw Error("distributed lattice: two leaves overlap (a bug)");
  return n;
}

/// The lattice with its tets in the order `order` and its vertices renumbered by first use.
/// The tets `order` of `in`, in that order, their vertices renumbered by first use (id: old ->
/// new, 0xffffffff for the vertices left out).
lattice::BccLattice reordered(const lattice::BccLattice& in,
                              const std::vector<std::uint32_t>& order,
                              std::vector<std::uint32_t>& id) {
  lattice::BccLattice out;
  id.assign(in.vertices.size(), 0xffffffffu);
  out.tets.reserve(in.tets.size());
  out.tet_kind.reserve(in.tets.size());
  for (auto t : order) {
    std::array<std::uint32_t, 4> v;
    for (int i = 0; i < 4; ++i) {
      std::uint32_t& x = id[in.tets[t][i]];
      if (x == 0xffffffffu) {
        x = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(in.vertices[in.tets[t][i]]);
        out.vertex_kind.push_back(in.vertex_kind[in.tets[t][i]]);
      }
      v[i] = x;
    }
    out.tets.push_back(v);
    out.tet_kind.push_back(in.tet_kind[t]);
  }
  return out;
}

/// Marks, for every fill leaf (a leaf of t not in truth), the true leaves whose closed cells
/// touch it: those are not exact (a leaf's tets depend on every leaf touching it).
void mark_touching_fill(const tree::Octree& t, std::unordered_map<tree::NodeId, TrueLeaf>& truth) {
  std::vector<tree::NodeId> stack;
  t.for_each_leaf([&](tree::NodeId fill) {
    if (truth.count(fill)) return;
    const Box<3> b = t.cell(fill);
    stack.assign(1, t.root());
    while (!stack.empty()) {
      const tree::NodeId n = stack.back();
      stack.pop_back();
      const Box<3> c = t.cell(n);
      bool meets = true;
      for (int a = 0; a < 3; ++a) meets = meets && c.lo[a] <= b.hi[a] && b.lo[a] <= c.hi[a];
      if (!meets) continue;
      if (!t.is_leaf(n)) {
        for (int k = 0; k < 8; ++k) stack.push_back(t.child(n, k));
      } else if (const auto it = truth.find(n); it != truth.end()) {
        it->second.exact = false;
      }
    }
  });
}

}  // namespace

LocalLattice build_local_lattice(const BandForest& f, const std::vector<HaloLeaf>& halo,
                                 int full_layers) {
  const auto& p = f.params();
  auto t = tree::Octree::build(std::vector<Vec<3>>{}, p.origin, p.side,
                               {.capacity = 1, .max_depth = p.depth});
  std::unordered_map<tree::NodeId, TrueLeaf> truth;
  int rank = 0;
  MPI_Comm_rank(f.comm(), &rank);
  const auto own = f.leaves();
  for (std::size_t i = 0; i < own.size(); ++i)
    truth[insert_leaf(t, own[i])] = {f.first_leaf() + static_cast<std::int64_t>(i), rank, 0};
  // Beyond full_layers only the finest leaves (the band, where warping chains run).
  for (const auto& h : halo)
    if (h.layer <= full_layers || h.key.level == p.depth)
      truth[insert_leaf(t, h.key)] = {h.global_index, h.owner, h.layer};
  tree::balance(t, {.kind = tree::BalanceKind::face_edge});
  mark_touching_fill(t, truth);
  const lattice::BccLattice raw = lattice::graded_bcc_lattice(t, {.tet_cells = true});

  const std::size_t n = raw.tets.size();
  std::vector<std::int64_t> leaf(n, -1);
  std::vector<int> owner(n, -1), layer(n, -1);
  std::vector<char> is_exact(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto it = truth.find(raw.tet_cell[k]);
    if (it == truth.end()) continue;
    leaf[k] = it->second.global_index;
    owner[k] = it->second.rank;
    layer[k] = it->second.layer;
    is_exact[k] = it->second.exact;
  }
  auto exact = [&](std::size_t k) { return is_exact[k] != 0; };
  // Only the exact tets, in serial order (stable: a leaf's tets keep their emission order). The
  // others would only mislead: coarse fill tets may even be crossed by the surface.
  std::vector<std::uint32_t> order;
  for (std::size_t k = 0; k < n; ++k)
    if (exact(k)) order.push_back(static_cast<std::uint32_t>(k));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return leaf[a] < leaf[b]; });
  std::vector<std::uint32_t> id;
  LocalLattice out;
  out.lattice = reordered(raw, order, id);
  const std::size_t m = order.size();
  out.tet_leaf.resize(m);
  out.tet_rank.resize(m);
  out.tet_layer.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    out.tet_leaf[k] = leaf[order[k]];
    out.tet_rank[k] = owner[order[k]];
    out.tet_layer[k] = layer[order[k]];
  }
  // Complete: no inexact tet (fill cell or outermost layer) around the vertex.
  out.vertex_complete.assign(out.lattice.vertices.size(), 1);
  for (std::size_t k = 0; k < n; ++k)
    if (!exact(k))
      for (auto v : raw.tets[k])
        if (id[v] != 0xffffffffu) out.vertex_complete[id[v]] = 0;
  return out;
}

}  // namespace treemesh::distributed
