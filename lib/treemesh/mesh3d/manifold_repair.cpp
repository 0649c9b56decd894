// Boundary faces of a tet mesh and the removal of tets at non-manifold boundary edges
// (manifold_repair.h).
#include "treemesh/mesh3d/manifold_repair.h"

#include "treemesh/geometry/tet_boundary.h"

#include <algorithm>
#include <numeric>

namespace treemesh::mesh {

namespace {

using Tri = std::array<std::uint32_t, 3>;

std::size_t find(std::vector<std::size_t>& parent, std::size_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

std::vector<std::uint64_t> non_manifold_boundary_edges(const TetMesh& m) {
  std::vector<std::uint64_t> e;
  e.reserve(3 * m.boundary.size());
  for (const auto& f : m.boundary)
    for (int i = 0; i < 3; ++i) e.push_back(edge_key(f[i], f[(i + 1) % 3]));
  std::sort(e.begin(), e.end());
  std::vector<std::uint64_t> bad;
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j] == e[i]) ++j;
    if (j - i != 2) bad.push_back(e[i]);
    i = j;
  }
  return bad;
}

bool repair_non_manifold_edges(TetMesh& m, ManifoldRepairStats* stats, int max_passes) {
  ManifoldRepairStats local;
  ManifoldRepairStats& st = stats ? *stats : local;
  st = {};
  bool ok = false;
  for (int pass = 0; pass < max_passes; ++pass) {
    const std::vector<std::uint64_t> bad = non_manifold_boundary_edges(m);
    if (bad.empty()) {
      ok = true;
      break;
    }
    ++st.passes;
    st.non_manifold_edges += bad.size();
    // Tets incident to a vertex of a bad edge (CSR over those vertices only).
    std::vector<std::uint32_t> verts;
    for (auto e : bad) verts.push_back(std::uint32_t(e >> 32)), verts.push_back(std::uint32_t(e));
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    std::vector<std::vector<std::uint32_t>> around(verts.size());
    for (std::uint32_t t = 0; t < m.cells.size(); ++t)
      for (auto v : m.cells[t]) {
        const auto it = std::lower_bound(verts.begin(), verts.end(), v);
        if (it != verts.end() && *it == v) around[std::size_t(it - verts.begin())].push_back(t);
      }
    auto tets_at = [&](std::uint32_t v) -> const std::vector<std::uint32_t>& {
      return around[std::size_t(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin())];
    };
    std::vector<char> remove(m.cells.size(), 0);
    for (auto e : bad) {
      const std::uint32_t a = std::uint32_t(e >> 32), b = std::uint32_t(e);
      std::vector<std::uint32_t> fan;  // tets containing edge ab
      for (auto t : tets_at(a)) {
        const auto& c = m.cells[t];
        if (std::find(c.begin(), c.end(), b) != c.end()) fan.push_back(t);
      }
      // Tets with edge ab are linked when they share a face abx: the same third vertex x.
      std::vector<std::size_t> parent(fan.size());
      std::iota(parent.begin(), parent.end(), std::size_t{0});
      auto others = [&](std::uint32_t t) {
        std::array<std::uint32_t, 2> o{};
        int k = 0;
        for (auto v : m.cells[t])
          if (v != a && v != b) o[k++] = v;
        return o;
      };
      for (std::size_t i = 0; i < fan.size(); ++i)
        for (std::size_t j = i + 1; j < fan.size(); ++j) {
          const auto oi = others(fan[i]), oj = others(fan[j]);
          if (oi[0] == oj[0] || oi[0] == oj[1] || oi[1] == oj[0] || oi[1] == oj[1])
            parent[find(parent, i)] = find(parent, j);
        }
      std::vector<double> vol(fan.size(), 0.0);
      for (std::size_t i = 0; i < fan.size(); ++i)
        vol[find(parent, i)] += volume6(m, m.cells[fan[i]]);
      const std::size_t keep =
          std::size_t(std::max_element(vol.begin(), vol.end()) - vol.begin());
      for (std::size_t i = 0; i < fan.size(); ++i)
        if (find(parent, i) != keep) remove[fan[i]] = 1;
    }
    std::size_t k = 0;
    for (std::size_t t = 0; t < m.cells.size(); ++t) {
      if (remove[t]) {
        ++st.removed_tets;
        st.removed_volume += volume6(m, m.cells[t]) / 6;
        continue;
      }
      m.cells[k] = m.cells[t];
      if (!m.cell_region.empty()) m.cell_region[k] = m.cell_region[t];
      ++k;
    }
    m.cells.resize(k);
    if (!m.cell_region.empty()) m.cell_region.resize(k);
    compute_tet_boundary(m);
  }
  compact_vertices(m);
  return ok;
}

}  // namespace treemesh::mesh
