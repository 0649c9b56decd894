// The exact-boundary contract checked (exact_boundary.h).
#include "treemesh/check/exact_boundary.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"
#include "treemesh/surface/group_index.h"

namespace treemesh::mesh {

namespace {

double dist2(const Vec<3>& a, const Vec<3>& b) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
  return d;
}

/// Boundary vertices in a hash grid of side `c`.
class VertexGrid {
 public:
  VertexGrid(const TetMesh& m, const std::vector<std::uint32_t>& vs, double c) : m_(m), c_(c) {
    for (auto v : vs) cells_[key(m.vertices[v])].push_back(v);
  }
  /// Calls f(v) for the vertices in the 27 cells around p.
  template <class F>
  void around(const Vec<3>& p, F&& f) const {
    const std::int64_t i = cell(p[0]), j = cell(p[1]), k = cell(p[2]);
    for (std::int64_t a = i - 1; a <= i + 1; ++a)
      for (std::int64_t b = j - 1; b <= j + 1; ++b)
        for (std::int64_t d = k - 1; d <= k + 1; ++d) {
          const auto it = cells_.find(pack(a, b, d));
          if (it != cells_.end())
            for (auto v : it->second) f(v);
        }
  }

 private:
  std::int64_t cell(double x) const { return static_cast<std::int64_t>(std::floor(x / c_)); }
  static std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::uint64_t>(i) * 73856093u ^ static_cast<std::uint64_t>(j) * 19349663u ^
           static_cast<std::uint64_t>(k) * 83492791u;
  }
  std::uint64_t key(const Vec<3>& p) const { return pack(cell(p[0]), cell(p[1]), cell(p[2])); }
  const TetMesh& m_;
  double c_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

/// What the checks share: the mesh's boundary vertices in a grid, the report, the first failure.
struct Checking {
  const TetMesh& m;
  const TriangleSurface& s;
  double tol;
  double mean;  // mean boundary edge length: the grid's cell and the curve sampling step
  std::vector<std::uint32_t> bv;
  std::unique_ptr<VertexGrid> grid;
  ExactBoundaryReport r;
  void fail(const std::string& what) {
    if (r.ok) r.first_problem = what;
    r.ok = false;
  }
};

/// Every corner is a mesh vertex.
void check_corners(Checking& k, const SurfaceFeatures& f) {
  const TetMesh& m = k.m;  // not a structured binding: clang 14 cannot capture those
  const TriangleSurface& s = k.s;
  const double tol = k.tol;
  auto& r = k.r;
  r.corners = f.corners.size();
  for (auto c : f.corners) {
    bool found = false;
    k.grid->around(s.vertices[c], [&](std::uint32_t v) {
      found = found || dist2(m.vertices[v], s.vertices[c]) <= tol * tol;
    });
    if (!found) {
      ++r.corners_missing;
      k.fail("corner " + std::to_string(c) + " at " + to_string<3>(s.vertices[c]) +
             " is not a mesh vertex");
    }
  }
}

/// Feature curves: the mesh vertices on a curve, in order along it, are joined by boundary
/// edges, from its first point to its last (a chain of chords for a curved curve); a loop's
/// last one back to its first.
void check_curves(Checking& k, const SurfaceFeatures& f) {
  const TetMesh& m = k.m;  // not a structured binding: clang 14 cannot capture those
  const TriangleSurface& s = k.s;
  const double tol = k.tol;
  auto& r = k.r;
  const double mean = k.mean;
  std::unordered_set<std::uint64_t> bedges;
  for (const auto& t : m.boundary)
    for (int i = 0; i < 3; ++i) bedges.insert(edge_key(t[i], t[(i + 1) % 3]));
  r.curves = f.curves.size();
  for (std::size_t ci = 0; ci < f.curves.size(); ++ci) {
    const auto& c = f.curves[ci];
    std::vector<std::pair<double, std::uint32_t>> on;  // (arc parameter, vertex)
    double arc = 0;
    for (std::size_t j = 1; j < c.vertices.size(); ++j) {
      const Vec<3>& a = s.vertices[c.vertices[j - 1]];
      const Vec<3>& b = s.vertices[c.vertices[j]];
      const double len = std::sqrt(dist2(a, b));
      const int steps = static_cast<int>(std::ceil(len / mean)) + 1;
      for (int i = 0; i <= steps; ++i) {
        Vec<3> p;
        for (int d = 0; d < 3; ++d) p[d] = a[d] + (b[d] - a[d]) * i / steps;
        k.grid->around(p, [&](std::uint32_t v) {
          double u = 0;
          if (dist2(closest_on_segment(m.vertices[v], a, b, &u), m.vertices[v]) <= tol * tol)
            on.emplace_back(arc + u * len, v);
        });
      }
      arc += len;
    }
    std::sort(on.begin(), on.end());
    std::vector<std::uint32_t> chain;
    for (const auto& [t, v] : on)
      if (std::find(chain.begin(), chain.end(), v) == chain.end()) chain.push_back(v);
    // An open curve runs from corner to corner; a loop has no ends (its first input vertex is
    // where the input's order happens to start it), so its chain only has to close.
    bool ok = chain.size() >= 2 &&
              (c.closed ||
               (dist2(m.vertices[chain.front()], s.vertices[c.vertices.front()]) <= tol * tol &&
                dist2(m.vertices[chain.back()], s.vertices[c.vertices.back()]) <= tol * tol));
    for (std::size_t i = 0; ok && i + 1 < chain.size(); ++i)
      ok = bedges.count(edge_key(chain[i], chain[i + 1])) > 0;
    if (ok && c.closed) ok = bedges.count(edge_key(chain.back(), chain.front())) > 0;
    if (!ok) {
      ++r.curves_broken;
      k.fail("feature curve " + std::to_string(ci) + " from " +
             to_string<3>(s.vertices[c.vertices.front()]) +
             " is not a chain of mesh boundary edges with their vertices on it (" +
             std::to_string(chain.size()) + " mesh vertices on it)");
    }
  }
}

/// Every boundary vertex on the surface.
void check_vertices(Checking& k, const SurfaceIndex& index) {
  const TetMesh& m = k.m;  // not a structured binding: clang 14 cannot capture those
  const TriangleSurface& s = k.s;
  const double tol = k.tol;
  auto& r = k.r;
  // The distances in parallel (the index's queries are const), the verdicts in vertex order.
  std::vector<double> dist(k.bv.size());
  parallel::for_chunks(k.bv.size(), 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Vec<3>& x = m.vertices[k.bv[i]];
      const auto& c = s.triangles[index.nearest_triangle(x)];
      dist[i] = std::sqrt(
          dist2(closest_on_triangle(x, s.vertices[c[0]], s.vertices[c[1]], s.vertices[c[2]]), x));
    }
  });
  for (std::size_t i = 0; i < k.bv.size(); ++i) {
    const auto v = k.bv[i];
    const double d = dist[i];
    r.max_surface_distance = std::max(r.max_surface_distance, d);
    if (d > tol) {
      ++r.vertices_off_surface;
      k.fail("boundary vertex " + std::to_string(v) + " at " + to_string<3>(m.vertices[v]) +
             " is " + std::to_string(d) + " off the surface");
    }
  }
}

/// Every boundary triangle on its marker's group.
void check_groups(Checking& k) {
  const TetMesh& m = k.m;  // not a structured binding: clang 14 cannot capture those
  const TriangleSurface& s = k.s;
  const double tol = k.tol;
  auto& r = k.r;
  const GroupIndex groups(s);
  // A vertex is in about six boundary triangles, mostly of one group: each (vertex, group)
  // pair is answered once, the pairs in parallel (after build_trees the queries are const).
  const auto key_of = [](std::uint32_t v, int g) {
    return (std::uint64_t{v} << 32) | static_cast<std::uint32_t>(g);
  };
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * m.boundary.size());
  for (std::size_t t = 0; t < m.boundary.size(); ++t)
    if (groups.has(m.boundary_marker[t]))
      for (auto v : m.boundary[t]) keys.push_back(key_of(v, m.boundary_marker[t]));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<char> on_group(keys.size(), 0);
  groups.build_trees();
  parallel::for_chunks(keys.size(), 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const auto v = static_cast<std::uint32_t>(keys[i] >> 32);
      const auto g = static_cast<int>(static_cast<std::uint32_t>(keys[i]));
      on_group[i] = groups.within(g, m.vertices[v], tol);
    }
  });
  for (std::size_t t = 0; t < m.boundary.size(); ++t) {
    const int g = m.boundary_marker[t];
    bool in = groups.has(g);
    for (auto v : m.boundary[t]) {
      if (!in) break;
      in = on_group[std::lower_bound(keys.begin(), keys.end(), key_of(v, g)) - keys.begin()];
    }
    if (!in) {
      ++r.triangles_off_group;
      k.fail("boundary triangle " + std::to_string(t) + " is not inside its group " +
             std::to_string(g));
    }
  }
}

}  // namespace

ExactBoundaryReport check_exact_boundary(const TetMesh& m, const TriangleSurface& s,
                                         const SurfaceIndex& index, const SurfaceFeatures& f,
                                         double tol) {
  Checking k{m, s, tol, 1, {}, nullptr, {}};
  for (const auto& t : m.boundary) k.bv.insert(k.bv.end(), t.begin(), t.end());
  std::sort(k.bv.begin(), k.bv.end());
  k.bv.erase(std::unique(k.bv.begin(), k.bv.end()), k.bv.end());
  k.r.boundary_vertices = k.bv.size();
  k.r.boundary_triangles = m.boundary.size();
  double mean = 0;
  for (const auto& t : m.boundary) mean += std::sqrt(dist2(m.vertices[t[0]], m.vertices[t[1]]));
  k.mean = m.boundary.empty() ? 1 : std::max(mean / m.boundary.size(), 1e-300);
  k.grid = std::make_unique<VertexGrid>(m, k.bv, k.mean);
  check_corners(k, f);
  check_curves(k, f);
  check_vertices(k, index);
  check_groups(k);
  return k.r;
}

}  // namespace treemesh::mesh
