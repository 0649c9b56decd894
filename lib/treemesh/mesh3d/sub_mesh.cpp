// A part of a tet mesh cut out and put back (sub_mesh.h).
#include "treemesh/mesh3d/sub_mesh.h"

#include <algorithm>
#include <limits>
#include <string>

#include "treemesh/core/error.h"

namespace treemesh::mesh {

namespace {
bool touches(const std::vector<char>& flag, const TetMesh::Cell& c) {
  return flag[c[0]] || flag[c[1]] || flag[c[2]] || flag[c[3]];
}
}  // namespace

SubMesh cut_out(const TetMesh& m, const std::vector<char>& flags, int rings) {
  if (flags.size() != m.vertices.size())
    throw ParameterError("cut_out: " + std::to_string(flags.size()) + " flags for " +
                         std::to_string(m.vertices.size()) + " vertices");
  if (rings < 0) throw ParameterError("cut_out: rings must be >= 0, not " + std::to_string(rings));
  SubMesh part;
  part.grown = flags;
  for (int r = 0; r < rings; ++r) {
    std::vector<char> next = part.grown;
    for (const auto& c : m.cells)
      if (touches(part.grown, c))
        for (auto v : c) next[v] = 1;
    part.grown = std::move(next);
  }
  const bool regions = m.cell_region.size() == m.cells.size();
  std::vector<char> in(m.vertices.size(), 0);
  for (std::uint32_t t = 0; t < m.cells.size(); ++t) {
    const auto& c = m.cells[t];
    if (touches(part.grown, c)) {
      part.cells.push_back(t);
      for (auto v : c) in[v] = 1;
    }
  }
  part.local.assign(m.vertices.size(), SubMesh::kOut);
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
    if (in[v]) {
      part.local[v] = static_cast<std::uint32_t>(part.global.size());
      part.global.push_back(v);
      part.mesh.vertices.push_back(m.vertices[v]);
    }
  const double inf = std::numeric_limits<double>::infinity();
  part.outside_box = {{inf, inf, inf}, {-inf, -inf, -inf}};
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
    if (!in[v])
      for (int a = 0; a < 3; ++a) {
        part.outside_box.lo[a] = std::min(part.outside_box.lo[a], m.vertices[v][a]);
        part.outside_box.hi[a] = std::max(part.outside_box.hi[a], m.vertices[v][a]);
      }
  const auto& L = part.local;
  {  // complete: as many tets around it in the part as in the mesh
    std::vector<std::uint32_t> around(m.vertices.size(), 0);
    for (const auto& c : m.cells)
      for (auto v : c) ++around[v];
    for (auto t : part.cells)
      for (auto v : m.cells[t]) --around[v];
    part.complete.resize(part.global.size());
    for (std::size_t l = 0; l < part.global.size(); ++l)
      part.complete[l] = around[part.global[l]] == 0;
  }
  for (auto t : part.cells) {
    const auto& c = m.cells[t];
    part.mesh.cells.push_back({L[c[0]], L[c[1]], L[c[2]], L[c[3]]});
    part.mesh.cell_region.push_back(regions ? m.cell_region[t] : 0);
  }
  const bool markers = m.boundary_marker.size() == m.boundary.size();
  for (std::uint32_t b = 0; b < m.boundary.size(); ++b) {
    const auto& f = m.boundary[b];
    if (!(part.grown[f[0]] || part.grown[f[1]] || part.grown[f[2]])) continue;
    if (L[f[0]] == SubMesh::kOut || L[f[1]] == SubMesh::kOut || L[f[2]] == SubMesh::kOut)
      continue;  // (a listed triangle on no tet of the part)
    part.faces.push_back(b);
    part.mesh.boundary.push_back({L[f[0]], L[f[1]], L[f[2]]});
    part.mesh.boundary_marker.push_back(markers ? m.boundary_marker[b] : 0);
  }
  return part;
}

void put_back(TetMesh& m, const SubMesh& part) {
  const auto& sub = part.mesh;
  const auto& G = part.global;
  if (sub.vertices.size() != G.size() || sub.boundary.size() != part.faces.size())
    throw Error("put_back: the part has " + std::to_string(sub.boundary.size()) +
                " boundary triangles for " + std::to_string(part.faces.size()) + " (a bug)");
  for (std::uint32_t l = 0; l < G.size(); ++l) m.vertices[G[l]] = sub.vertices[l];
  for (std::size_t b = 0; b < part.faces.size(); ++b) {
    const auto& f = sub.boundary[b];
    m.boundary[part.faces[b]] = {G[f[0]], G[f[1]], G[f[2]]};
    if (part.faces[b] < m.boundary_marker.size())
      m.boundary_marker[part.faces[b]] = sub.boundary_marker[b];
  }
  // The part's tets that are still its own come first, in order (flips keep the tets they do
  // not replace in order and append the tets they make): matched against the original tets,
  // they keep their slots; the others (dead) leave, and the made ones go to the end.
  const std::size_t n = part.cells.size();
  std::vector<char> alive(n, 0);
  std::size_t i = 0, j = 0;
  for (; j < sub.cells.size(); ++j) {
    const auto& c = sub.cells[j];
    const TetMesh::Cell g{G[c[0]], G[c[1]], G[c[2]], G[c[3]]};
    std::size_t k = i;
    while (k < n && m.cells[part.cells[k]] != g) ++k;
    if (k == n) break;  // j starts the made tets
    alive[k] = 1;
    i = k + 1;
  }
  const bool regions = m.cell_region.size() == m.cells.size();
  std::size_t w = 0, p = 0;
  for (std::size_t t = 0; t < m.cells.size(); ++t) {
    if (p < n && part.cells[p] == t) {
      if (!alive[p++]) continue;
    }
    m.cells[w] = m.cells[t];
    if (regions) m.cell_region[w] = m.cell_region[t];
    ++w;
  }
  m.cells.resize(w);
  if (regions) m.cell_region.resize(w);
  for (; j < sub.cells.size(); ++j) {
    const auto& c = sub.cells[j];
    m.cells.push_back({G[c[0]], G[c[1]], G[c[2]], G[c[3]]});
    if (regions) m.cell_region.push_back(sub.cell_region[j]);
  }
}

}  // namespace treemesh::mesh
