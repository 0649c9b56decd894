// The 3D mesher's band refinement (band_refine.h).
#include "treemesh/mesh3d/band_refine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"

namespace treemesh::mesh {

double finest_side_for(double h) {
  return std::ldexp(1.0, static_cast<int>(std::floor(std::log2(h))));
}

BandRoot band_root(const Box<3>& bbox, double h_req) {
  BandRoot r;
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, bbox.hi[a] - bbox.lo[a]);
  r.finest_side = finest_side_for(h_req);
  const double hf = r.finest_side;
  r.side = hf;
  while (r.side < extent + 6 * hf) r.side *= 2, ++r.depth;
  for (int a = 0; a < 3; ++a) {
    const double c = 0.5 * (bbox.lo[a] + bbox.hi[a]);
    r.origin[a] = std::floor((c - 0.5 * r.side) / hf) * hf;  // on the finest grid
  }
  return r;
}

BandSplit band_split(const SurfaceIndex& index, const BandRefineParams& p, const Box<3>& b,
                     std::size_t points_in_cell) {
  const double hf = std::ldexp(p.side, -p.depth);
  const double h = b.hi[0] - b.lo[0];
  if (p.max_size > 0 && h > p.max_size) return BandSplit::max_size;
  Box<3> g = b;
  for (int a = 0; a < 3; ++a) g.lo[a] -= 2 * hf, g.hi[a] += 2 * hf;
  if (index.meets(g)) return BandSplit::band;
  if (points_in_cell >= 2) return BandSplit::points;
  if (p.size_function) {
    Vec<3> c;
    for (int a = 0; a < 3; ++a) c[a] = 0.5 * (b.lo[a] + b.hi[a]);
    const double want = p.size_function(c);
    if (std::isfinite(want) && want > 0 && h > want && index.side(c) > 0)
      return BandSplit::size_function;
  }
  return BandSplit::none;
}

namespace {
/// The local refinement rules (band_refine.h) for a cell at or below the finest level: 0 no
/// split, 1 thickness, 2 deviation.
int local_split(const SurfaceIndex& index, const BandRefineParams& p, const Box<3>& b) {
  const double h = b.hi[0] - b.lo[0];
  Box<3> g = b;
  for (int a = 0; a < 3; ++a) g.lo[a] -= h, g.hi[a] += h;  // 2 children's sides
  if (!index.meets(g)) return 0;
  if (p.thickness && p.thickness(g) < 2 * h) return 1;
  if (p.deviation && p.deviation(g) > p.max_deviation * h) return 2;
  return 0;
}
}  // namespace

tree::Octree refine_band(const SurfaceIndex& index, const BandRefineParams& p,
                         std::size_t* point_splits, std::size_t* thin_splits,
                         std::size_t* deviation_splits) {
  const double hf = std::ldexp(p.side, -p.depth);
  const int extra = p.thickness || p.deviation ? std::max(0, p.extra_depth) : 0;
  std::size_t splits = 0, thin = 0, bent = 0;
  auto t = tree::Octree::build(std::vector<Vec<3>>{}, p.origin, p.side,
                               {.capacity = 1, .max_depth = p.depth + extra});
  if (p.progress) p.progress({"tree", 0, 0});
  // Refinement, depth first; each stack entry carries the range of its cell's refine points in
  // `pts` (partitioned by octant on every split, as the point octree does).
  std::vector<Vec<3>> pts;
  for (const auto& q : p.refine_points) {
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && q[a] >= p.origin[a] && q[a] <= p.origin[a] + p.side;
    if (in) pts.push_back(q);
  }
  struct Entry {
    tree::NodeId node;
    std::size_t begin, end;
  };
  std::vector<Entry> stack{{t.root(), 0, pts.size()}};
  std::size_t done = 0, leaves = 1;  // each split turns one leaf into eight
  while (!stack.empty()) {
    const Entry e = stack.back();
    stack.pop_back();
    if ((++done & 0xfff) == 0) {
      if (p.progress && (done & 0xffff) == 0) p.progress({"tree", leaves, 0});
      if (leaves > p.max_leaves)
        throw LimitError("the octree refinement passed " + std::to_string(p.max_leaves) +
                         " leaves at finest side " + number_string(hf) +
                         ", where their lattice alone would exceed max_memory" +
                         (p.max_memory
                              ? " = " + number_string(std::round(p.max_memory / 1e6)) + " MB"
                              : std::string()) +
                         "; raise min_size or max_memory");
    }
    const int level = t.node(e.node).level;
    if (level >= p.depth) {
      if (level >= p.depth + extra) continue;
      const int why = local_split(index, p, t.cell(e.node));
      if (why == 0) continue;
      ++thin;
      bent += why == 2;
      const auto first = t.split(e.node);
      leaves += 7;
      for (int k = 0; k < 8; ++k) stack.push_back({first + k, e.begin, e.begin});
      continue;
    }
    const BandSplit why = band_split(index, p, t.cell(e.node), e.end - e.begin);
    if (why == BandSplit::points) ++splits;
    if (why == BandSplit::none) continue;
    const Box<3> b = t.cell(e.node);
    const auto first = t.split(e.node);
    leaves += 7;
    // Partition the points by slot (bit a set: the high side of axis a; the tie p[a] == mid
    // goes low, as in orthtree.h): by z into halves, by y into quarters, by x into eighths.
    std::array<std::size_t, 9> bound{};
    bound[0] = e.begin;
    bound[8] = e.end;
    for (int a = 2, step = 8; a >= 0; --a, step /= 2) {
      const double mid = 0.5 * (b.lo[a] + b.hi[a]);
      for (int k = 0; k < 8; k += step) {
        const auto lo = pts.begin() + static_cast<std::ptrdiff_t>(bound[k]);
        const auto hi = pts.begin() + static_cast<std::ptrdiff_t>(bound[k + step]);
        bound[k + step / 2] = static_cast<std::size_t>(
            std::partition(lo, hi, [&](const Vec<3>& q) { return q[a] <= mid; }) - pts.begin());
      }
    }
    for (int k = 0; k < 8; ++k) stack.push_back({first + k, bound[k], bound[k + 1]});
  }
  if (point_splits) *point_splits = splits;
  if (thin_splits) *thin_splits = thin;
  if (deviation_splits) *deviation_splits = bent;
  return t;
}

}  // namespace treemesh::mesh
