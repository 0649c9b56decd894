// Small input angles of a PSLG and the triangles near them (input_angles.h).
#include "treemesh/check/input_angles.h"

#include <algorithm>
#include <cmath>

namespace treemesh::mesh {

namespace {
struct Spoke {
  double dir;        // radians in (-pi, pi]
  double length;     // segment length
};
}  // namespace

std::vector<InputWedge> small_input_wedges(const Pslg& pslg, const InputDomain& domain,
                                           double bound_deg) {
  std::vector<std::vector<Spoke>> spokes(pslg.vertices.size());
  for (const auto& s : pslg.segments) {
    const Vec<2>& a = pslg.vertices[s[0]];
    const Vec<2>& b = pslg.vertices[s[1]];
    const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
    if (!(len > 0)) continue;
    spokes[s[0]].push_back({std::atan2(dy, dx), len});
    spokes[s[1]].push_back({std::atan2(-dy, -dx), len});
  }
  std::vector<InputWedge> out;
  for (std::uint32_t v = 0; v < spokes.size(); ++v) {
    auto& sp = spokes[v];
    if (sp.size() < 2) continue;
    std::sort(sp.begin(), sp.end(), [](const Spoke& x, const Spoke& y) { return x.dir < y.dir; });
    for (std::size_t i = 0; i < sp.size(); ++i) {
      const Spoke& lo = sp[i];
      const Spoke& hi = sp[(i + 1) % sp.size()];
      double gap = hi.dir - lo.dir;
      if (i + 1 == sp.size()) gap += 2 * M_PI;
      const double deg = gap * 180.0 / M_PI;
      if (!(deg < bound_deg)) continue;
      // Probe the wedge on its bisector, well inside the shorter spoke.
      const double mid = lo.dir + 0.5 * gap;
      const double r = 1e-3 * std::min(lo.length, hi.length);
      const Vec<2>& p = pslg.vertices[v];
      if (domain.classify({p[0] + r * std::cos(mid), p[1] + r * std::sin(mid)}).inside)
        out.push_back({v, deg});
    }
  }
  return out;
}

std::vector<char> near_small_wedges(const TriMesh& m, const Pslg& pslg,
                                    const std::vector<InputWedge>& wedges, double radius_factor) {
  // Radius per apex: the shortest segment at the apex, times the factor.
  std::vector<double> shortest(pslg.vertices.size(), INFINITY);
  for (const auto& s : pslg.segments) {
    const double len = std::hypot(pslg.vertices[s[1]][0] - pslg.vertices[s[0]][0],
                                  pslg.vertices[s[1]][1] - pslg.vertices[s[0]][1]);
    shortest[s[0]] = std::min(shortest[s[0]], len);
    shortest[s[1]] = std::min(shortest[s[1]], len);
  }
  struct Disk {
    Vec<2> c;
    double r2;
  };
  std::vector<Disk> disks;
  for (const auto& w : wedges) {
    const double r = radius_factor * shortest[w.vertex];
    disks.push_back({pslg.vertices[w.vertex], r * r});
  }
  std::vector<char> near(m.cells.size(), 0);
  if (disks.empty()) return near;
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (auto v : m.cells[c]) {
      const Vec<2>& p = m.vertices[v];
      for (const auto& d : disks) {
        const double dx = p[0] - d.c[0], dy = p[1] - d.c[1];
        if (dx * dx + dy * dy <= d.r2) {
          near[c] = 1;
          break;
        }
      }
      if (near[c]) break;
    }
  return near;
}

}  // namespace treemesh::mesh
