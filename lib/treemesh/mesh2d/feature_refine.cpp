// Quadtree refinement around PSLG features (see feature_refine.h). Candidate lists: each node
// keeps the features meeting its square grown by one cell size; children filter the parent's
// list (a child's grown square lies inside the parent's), so each test is local.
#include "treemesh/mesh2d/feature_refine.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/segment_box.h"
#include "treemesh/tree/balance.h"

namespace treemesh::mesh {

namespace {

struct Features {
  const Pslg& p;
  std::size_t nv;
  bool is_segment(std::uint32_t f) const { return f >= nv; }
  const std::array<std::uint32_t, 2>& seg(std::uint32_t f) const { return p.segments[f - nv]; }

  double squared_distance(std::uint32_t f, const Vec<2>& c) const {
    if (!is_segment(f)) return treemesh::squared_distance<2>(p.vertices[f], c);
    const auto& a = p.vertices[seg(f)[0]];
    const auto& b = p.vertices[seg(f)[1]];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double px = a[0] + t * dx - c[0], py = a[1] + t * dy - c[1];
    return px * px + py * py;
  }

  // Closed box test (segments: core/segment_box.h).
  bool meets_box(std::uint32_t f, const Box<2>& b) const {
    if (!is_segment(f)) return b.contains(p.vertices[f]);
    return segment_meets_box<2>(p.vertices[seg(f)[0]], p.vertices[seg(f)[1]], b);
  }

  bool share_vertex(std::uint32_t f, std::uint32_t g) const {
    if (f == g) return true;
    if (!is_segment(f) && !is_segment(g)) return false;
    if (!is_segment(f)) return seg(g)[0] == f || seg(g)[1] == f;
    if (!is_segment(g)) return seg(f)[0] == g || seg(f)[1] == g;
    const auto &s = seg(f), &t = seg(g);
    return s[0] == t[0] || s[0] == t[1] || s[1] == t[0] || s[1] == t[1];
  }
};

Box<2> grown(const Box<2>& b) {
  const double h = b.hi[0] - b.lo[0];
  return {{b.lo[0] - h, b.lo[1] - h}, {b.hi[0] + h, b.hi[1] + h}};
}

}  // namespace

RefinedQuadtree refine_around_features(const Pslg& p, const FeatureRefineParams& params) {
  Box<2> bbox{p.vertices.at(0), p.vertices.at(0)};
  for (const auto& v : p.vertices)
    for (int a = 0; a < 2; ++a) {
      bbox.lo[a] = std::min(bbox.lo[a], v[a]);
      bbox.hi[a] = std::max(bbox.hi[a], v[a]);
    }
  auto [origin, side] = tree::Quadtree::root_cube_for(bbox);
  const int rep = tree::Quadtree::max_representable_depth(origin, side);
  RefinedQuadtree out{tree::Quadtree::build(std::vector<Vec<2>>{}, origin, side,
                                            {.capacity = 1, .max_depth = std::min(params.max_depth, rep)}),
                      {}};
  auto& t = out.tree;
  auto& near = out.near;
  const Features F{p, p.vertices.size()};
  const std::uint32_t nf = static_cast<std::uint32_t>(p.vertices.size() + p.segments.size());
  near.resize(1);
  near[0].resize(nf);
  for (std::uint32_t f = 0; f < nf; ++f) near[0][f] = f;

  auto filter_into_children = [&](tree::NodeId n, tree::NodeId first) {
    if (near.size() < t.node_capacity()) near.resize(t.node_capacity());
    for (int s = 0; s < 4; ++s) {
      const Box<2> g = grown(t.cell(first + s));
      auto& dst = near[first + s];
      dst.clear();
      for (auto f : near[n])
        if (F.meets_box(f, g)) dst.push_back(f);
    }
    std::vector<std::uint32_t>().swap(near[n]);
  };

  std::vector<tree::NodeId> stack{t.root()};
  std::vector<std::uint32_t> in_disk;
  while (!stack.empty()) {
    const tree::NodeId n = stack.back();
    stack.pop_back();
    const Box<2> b = t.cell(n);
    const double h = b.hi[0] - b.lo[0];
    const Vec<2> c{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1])};
    bool split = params.size_bound && h > params.size_bound(c) &&
                 (!params.inside || !near[n].empty() || params.inside(c));
    if (!split) {
      const double r2 = std::pow(params.disk_factor * h, 2);
      in_disk.clear();
      for (auto f : near[n])
        if (F.squared_distance(f, c) <= r2) in_disk.push_back(f);
      for (std::size_t i = 0; i < in_disk.size() && !split; ++i)
        for (std::size_t j = i + 1; j < in_disk.size() && !split; ++j)
          split = !F.share_vertex(in_disk[i], in_disk[j]);
    }
    if (!split) continue;
    if (t.node(n).level >= t.max_depth())
      throw InputError("features too close to resolve near " + to_string<2>(c) +
                       ": the quadtree reached depth " + std::to_string(t.max_depth()) +
                       " (cell size " + to_string<1>({h}) + ")");
    const tree::NodeId first = t.split(n);
    filter_into_children(n, first);
    for (int s = 0; s < 4; ++s) stack.push_back(first + s);
  }

  // Balance, then give the leaves that balancing created their lists.
  std::vector<char> has_list(t.node_capacity(), 0);
  t.for_each_leaf([&](tree::NodeId n) { has_list[n] = 1; });
  tree::balance(t, {.kind = tree::BalanceKind::face});
  near.resize(t.node_capacity());
  has_list.resize(t.node_capacity(), 0);
  std::vector<tree::NodeId> order;
  t.for_each_leaf([&](tree::NodeId n) {
    if (!has_list[n]) order.push_back(n);
  });
  for (tree::NodeId leaf : order) {
    // Walk up to the ancestor that was a leaf before balancing, then filter down the path.
    std::vector<tree::NodeId> path{leaf};
    while (!has_list[path.back()]) path.push_back(t.node(path.back()).parent);
    for (std::size_t k = path.size() - 1; k > 0; --k) {
      const tree::NodeId parent = path[k], child = path[k - 1];
      if (has_list[child]) continue;
      const Box<2> g = grown(t.cell(child));
      auto& dst = near[child];
      dst.clear();
      for (auto f : near[parent])
        if (F.meets_box(f, g)) dst.push_back(f);
      has_list[child] = 1;
    }
  }
  return out;
}

}  // namespace treemesh::mesh
