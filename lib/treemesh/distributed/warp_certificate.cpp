// Certified warping decisions (warp_certificate.h): one pass in ascending vertex id over the
// dependency graph of the cuts.
#include "treemesh/distributed/warp_certificate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace treemesh::distributed {

std::vector<char> certified_vertices(const LocalLattice& ll, const mesh::SurfaceIndex& index,
                                     double alpha_max) {
  const auto& lat = ll.lattice;
  const std::size_t nv = lat.vertices.size();
  std::vector<signed char> sign(nv);
  for (std::size_t v = 0; v < nv; ++v)
    sign[v] = static_cast<signed char>(index.side(lat.vertices[v]));
  // The cut edges (strictly opposite signs) of tets with both signs, once each.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cuts;
  for (const auto& t : lat.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (sign[t[i]] * sign[t[j]] < 0)
          cuts.emplace_back(std::min(t[i], t[j]), std::max(t[i], t[j]));
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  // deps: (v, u) when cut (v, u) may violate v.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> deps;
  for (const auto& [a, b] : cuts) {
    const std::uint32_t in = sign[a] > 0 ? a : b, out = in == a ? b : a;
    double t = index.first_crossing(lat.vertices[in], lat.vertices[out]);
    if (!std::isfinite(t)) t = 0.5;
    const double near = alpha_max + 1e-9;
    if (t < near) deps.emplace_back(in, out);
    if (1 - t < near) deps.emplace_back(out, in);
  }
  std::sort(deps.begin(), deps.end());
  std::vector<char> cert(ll.vertex_complete.begin(), ll.vertex_complete.end());
  // Ascending v: every dependency u < v of a complete v is decided before it.
  for (std::size_t k = 0; k < deps.size(); ++k) {
    const auto [v, u] = deps[k];
    if (!cert[v]) continue;
    if (!ll.vertex_complete[u] || (u < v && !cert[u])) cert[v] = 0;
  }
  return cert;
}

}  // namespace treemesh::distributed
