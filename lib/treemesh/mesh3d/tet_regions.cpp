// Region ids per face-connected component of a tet mesh (tet_regions.h).
#include "treemesh/mesh3d/tet_regions.h"

#include <algorithm>
#include <numeric>

#include "treemesh/geometry/tet_boundary.h"

namespace treemesh::mesh {

namespace {
std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}
}  // namespace

std::size_t label_tet_regions(TetMesh& m) {
  const std::size_t n = m.cells.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  // Tets sharing a face are joined; the root of a component is its smallest tet.
  for_each_tet_face(m, [&](const std::uint32_t* uses, std::size_t k) {
    for (std::size_t i = 1; i < k; ++i) {
      const std::uint32_t a = root(parent, uses[0] >> 2), b = root(parent, uses[i] >> 2);
      if (a < b) parent[b] = a;
      else parent[a] = b;
    }
  });
  // Volumes per component, then ids by decreasing volume (ties: first tet).
  std::vector<double> vol(n, 0.0);
  for (std::uint32_t t = 0; t < n; ++t) {
    vol[root(parent, t)] += volume6(m, m.cells[t]);
  }
  std::vector<std::uint32_t> roots;
  for (std::uint32_t t = 0; t < n; ++t)
    if (parent[t] == t) roots.push_back(t);
  std::stable_sort(roots.begin(), roots.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return vol[a] > vol[b]; });
  std::vector<int> id(n, -1);
  for (std::size_t k = 0; k < roots.size(); ++k) id[roots[k]] = static_cast<int>(k);
  m.cell_region.resize(n);
  for (std::uint32_t t = 0; t < n; ++t) m.cell_region[t] = id[root(parent, t)];
  return roots.size();
}

}  // namespace treemesh::mesh
