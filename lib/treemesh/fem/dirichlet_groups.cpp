// Dirichlet data per boundary group (dirichlet_groups.h).
#include "treemesh/fem/dirichlet_groups.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/fem/lagrange_element.h"

namespace treemesh::fem {

namespace {

/// The P2 edge dofs, as (sorted vertex pair, dof), sorted for lookup.
template <int Dim>
std::vector<std::pair<std::array<std::uint32_t, 2>, std::uint32_t>> edge_dofs(
    const mesh::SimplexMesh<Dim>& m, const DofMap<Dim>& d) {
  std::vector<std::pair<std::array<std::uint32_t, 2>, std::uint32_t>> e;
  if (d.order != 2) return e;
  const auto per = static_cast<std::size_t>(d.per_cell);
  e.reserve(m.cells.size() * kEdges<Dim>.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (std::size_t k = 0; k < kEdges<Dim>.size(); ++k) {
      std::uint32_t a = m.cells[c][kEdges<Dim>[k][0]], b = m.cells[c][kEdges<Dim>[k][1]];
      if (a > b) std::swap(a, b);
      e.push_back({{a, b}, d.cell_dofs[c * per + Dim + 1 + k]});
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

}  // namespace

template <int Dim>
GroupDirichlet restrict_dirichlet_to_groups(const mesh::SimplexMesh<Dim>& m, DofMap<Dim>& d,
                                            const std::map<int, double>& value_by_marker) {
  if (value_by_marker.empty()) throw ParameterError("no boundary group has Dirichlet data");
  for (const auto& [k, v] : value_by_marker)
    if (!std::isfinite(v))
      throw ParameterError("the Dirichlet value of " + marker_name(m, k) + " is not finite");
  if (m.boundary.empty())
    throw InputError("the mesh has no boundary facets, so it names no boundary group");
  const auto edges = edge_dofs(m, d);
  GroupDirichlet g;
  g.value.assign(d.size(), 0.0);
  std::vector<int> owner(d.size(), -1);  // the marker that set the dof
  std::fill(d.on_boundary.begin(), d.on_boundary.end(), 0);
  auto set = [&](std::uint32_t dof, int marker, double v) {
    if (owner[dof] >= 0 && g.value[dof] != v) {
      const int a = std::min(owner[dof], marker), b = std::max(owner[dof], marker);
      throw InputError("the boundary groups " + marker_name(m, a) +
                       " (u = " + number_string(value_by_marker.at(a)) + ") and " +
                       marker_name(m, b) + " (u = " + number_string(value_by_marker.at(b)) +
                       ") meet at the point " + treemesh::to_string<Dim>(d.points[dof]) +
                       ": their Dirichlet values must agree");
    }
    if (owner[dof] != marker) ++g.dofs[marker];
    owner[dof] = marker;
    g.value[dof] = v;
    d.on_boundary[dof] = 1;
  };
  for (std::size_t f = 0; f < m.boundary.size(); ++f) {
    const int marker = m.boundary_marker[f];
    const auto it = value_by_marker.find(marker);
    if (it == value_by_marker.end()) continue;
    const auto& fv = m.boundary[f];
    for (const auto v : fv) set(v, marker, it->second);
    for (std::size_t i = 0; i < fv.size() && !edges.empty(); ++i) {
      std::uint32_t a = fv[i], b = fv[(i + 1) % fv.size()];
      if (fv.size() == 2 && i == 1) break;  // a 2D facet has one edge
      if (a > b) std::swap(a, b);
      const auto e =
          std::lower_bound(edges.begin(), edges.end(),
                           std::pair<std::array<std::uint32_t, 2>, std::uint32_t>{{a, b}, 0});
      if (e == edges.end() || e->first != std::array<std::uint32_t, 2>{a, b})
        throw InputError("boundary facet " + std::to_string(f) + " of " + marker_name(m, marker) +
                         " is not a facet of any cell");
      set(e->second, marker, it->second);
    }
  }
  for (const auto& [k, v] : value_by_marker)
    if (!g.dofs.count(k))
      throw InputError("the mesh has no boundary facet in group " + marker_name(m, k));
  return g;
}

template GroupDirichlet restrict_dirichlet_to_groups<2>(const mesh::SimplexMesh<2>&, DofMap<2>&,
                                                        const std::map<int, double>&);
template GroupDirichlet restrict_dirichlet_to_groups<3>(const mesh::SimplexMesh<3>&, DofMap<3>&,
                                                        const std::map<int, double>&);

}  // namespace treemesh::fem
