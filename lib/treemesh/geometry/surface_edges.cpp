// Half-edges grouped by undirected edge, components (surface_edges.h).
#include "treemesh/geometry/surface_edges.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>

#include "treemesh/core/error.h"

namespace treemesh::mesh {

SurfaceEdges::SurfaceEdges(const TriangleSurface& s) {
  const std::size_t nt = s.triangles.size();
  edges_.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = s.triangles[t][k], b = s.triangles[t][(k + 1) % 3];
      edges_.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(t), k,
                        a < b});
    }
  std::sort(edges_.begin(), edges_.end(), [](const HalfEdge& x, const HalfEdge& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    if (x.tri != y.tri) return x.tri < y.tri;
    return x.slot < y.slot;
  });
  group_of_.assign(3 * nt, 0);
  for (std::size_t i = 0; i < edges_.size();) {
    std::size_t j = i + 1;
    while (j < edges_.size() && edges_[j].lo == edges_[i].lo && edges_[j].hi == edges_[i].hi)
      ++j;
    const auto g = static_cast<std::uint32_t>(begin_.size());
    begin_.push_back(static_cast<std::uint32_t>(i));
    for (std::size_t k = i; k < j; ++k) group_of_[3 * edges_[k].tri + edges_[k].slot] = g;
    i = j;
  }
  begin_.push_back(static_cast<std::uint32_t>(edges_.size()));
}

std::size_t group_border_edges(const TriangleSurface& s) {
  if (single_group(s)) return 0;
  const SurfaceEdges edges(s);
  std::size_t borders = 0;
  for (std::uint32_t g = 0; g < edges.groups(); ++g) {
    const auto t0 = edges.at(g, 0).tri;
    for (std::size_t k = 1; k < edges.size(g); ++k) {
      if (tag_of(s, edges.at(g, k).tri) != tag_of(s, t0)) {
        ++borders;
        break;
      }
    }
  }
  return borders;
}

namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;  // the root is the smallest triangle of the set
  }

 private:
  std::vector<std::uint32_t> parent_;
};

std::vector<int> components_of(const TriangleSurface& s, const SurfaceEdges& edges) {
  const std::size_t nt = s.triangles.size();
  UnionFind uf(nt);
  for (std::uint32_t g = 0; g < edges.groups(); ++g)
    for (std::size_t k = 1; k < edges.size(g); ++k)
      uf.unite(edges.at(g, 0).tri, edges.at(g, k).tri);
  std::vector<int> label(nt, -1), comp(nt);
  int next = 0;
  for (std::uint32_t t = 0; t < nt; ++t) {
    const std::uint32_t r = uf.find(t);
    if (label[r] < 0) label[r] = next++;
    comp[t] = label[r];
  }
  return comp;
}

}  // namespace

std::vector<int> components(const TriangleSurface& s) {
  const std::size_t nv = s.vertices.size();
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (s.triangles[t][k] >= nv)
        throw InputError((s.source.empty() ? std::string() : s.source + ": ") + "triangle " +
                         std::to_string(t) + " references vertex " +
                         std::to_string(s.triangles[t][k]) + ", which does not exist (" +
                         (nv == 0 ? std::string("there are no vertices")
                                  : "vertices are numbered 0.." + std::to_string(nv - 1)) +
                         ")");
  return components_of(s, SurfaceEdges(s));
}

std::size_t orient_consistently(TriangleSurface& s) {
  const std::size_t nt = s.triangles.size();
  const SurfaceEdges edges(s);
  // flip[t]: 1 when t must be flipped, 0 when kept, -1 not reached yet.
  std::vector<signed char> flip(nt, -1);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t seed = 0; seed < nt; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t g = edges.group(t, k);
        if (edges.size(g) != 2) continue;
        const HalfEdge& a = edges.at(g, 0);
        const HalfEdge& b = edges.at(g, 1);
        if (a.lo == a.hi) continue;  // a repeated index: the checker's business
        const HalfEdge& mine = a.tri == t ? a : b;
        const HalfEdge& other = a.tri == t ? b : a;
        if (other.tri == t || flip[other.tri] >= 0) continue;
        // Opposite directions after flipping: (mine.forward ^ flip[t]) != (other.forward ^ f).
        const bool mine_dir = mine.forward != (flip[t] == 1);
        flip[other.tri] = static_cast<signed char>(other.forward == mine_dir ? 1 : 0);
        stack.push_back(other.tri);
      }
    }
  }
  std::size_t flipped = 0;
  for (std::size_t t = 0; t < nt; ++t)
    if (flip[t] == 1) std::swap(s.triangles[t][1], s.triangles[t][2]), ++flipped;
  return flipped;
}

}  // namespace treemesh::mesh
