// Point quadtree/octree: construction, geometry and dynamic updates.
//
// Follows the seed lecture ("Aufbau eines Quadtrees für Punktmengen") and de Berg et al. ch. 14:
// a cell splits at its midpoint while it holds more than k points and is above the maximum depth.
// What this implementation does differently from the lecture's recursive definition:
//  - construction is a most-significant-digit radix sort on the cells' Morton order: one pass
//    over a cell's points assigns each to one of 2^(L*Dim) sub-cells L levels down (L = 4 in 2D,
//    3 in 3D for large cells), then the L-level subtree is created from the bucket counts. The
//    resulting tree is exactly the lecture's (the same splits, the same tie rule); only the number
//    of passes over the points drops from d to about d / L.
//  - sub-cell indices are computed with one floating-point division and then corrected with exact
//    comparisons against the (exactly representable) split planes, so the tie rule p <= mid -> low
//    holds bit for bit.
#include "treemesh/tree/orthtree.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"

namespace treemesh::tree {

template <int Dim>
struct Orthtree<Dim>::Item {
  Point p;
  PointId id;
};

namespace {

// Spreads the low 4 bits of v so that bit b lands at bit b * Dim.
template <int Dim>
constexpr std::uint32_t spread_bits(std::uint32_t v) {
  std::uint32_t r = 0;
  for (int b = 0; b < 4; ++b) r |= ((v >> b) & 1u) << (b * Dim);
  return r;
}

template <int Dim>
struct SpreadTable {
  std::uint32_t t[16];
  constexpr SpreadTable() : t{} {
    for (std::uint32_t v = 0; v < 16; ++v) t[v] = spread_bits<Dim>(v);
  }
};

}  // namespace

// ---- root cube ---------------------------------------------------------------------------

template <int Dim>
std::pair<typename Orthtree<Dim>::Point, double> Orthtree<Dim>::root_cube_for(
    const Box<Dim>& bbox) {
  double extent = 0, maxabs = 0;
  for (int a = 0; a < Dim; ++a) {
    extent = std::max(extent, bbox.hi[a] - bbox.lo[a]);
    maxabs = std::max({maxabs, std::abs(bbox.lo[a]), std::abs(bbox.hi[a])});
  }
  if (extent == 0) extent = maxabs > 0 ? maxabs : 1.0;  // a single point: a cube around it
  int e = 0;
  std::frexp(extent, &e);  // extent in [2^(e-1), 2^e)
  double side = std::ldexp(1.0, e - 1);
  if (side < extent) side *= 2;
  // Align the origin to the coarsest grid S / 2^j that still lets the cube cover the box (a box
  // straddling a multiple of S cannot be covered with j = 0).
  for (;;) {
    for (int j = 0; j <= 8; ++j) {
      const double u = std::ldexp(side, -j);
      Point o{};
      bool fits = true;
      for (int a = 0; a < Dim; ++a) {
        o[a] = std::floor(bbox.lo[a] / u) * u;
        if (o[a] + side < bbox.hi[a]) fits = false;
      }
      if (fits) return {o, side};
    }
    side *= 2;
  }
}

template <int Dim>
int Orthtree<Dim>::max_representable_depth(const Point& origin, double side) {
  double m = 0;
  for (int a = 0; a < Dim; ++a) m = std::max({m, std::abs(origin[a]), std::abs(origin[a] + side)});
  // Planes at depth D are O + j h, h = side / 2^D, of magnitude <= m. With g the largest power of
  // two dividing every origin coordinate, they are multiples of min(g, h), so all are exact
  // doubles iff m / min(g, h) <= 2^53.
  double g = std::numeric_limits<double>::infinity();
  for (int a = 0; a < Dim; ++a) {
    if (origin[a] == 0) continue;
    int e = 0;
    std::frexp(origin[a], &e);
    double ga = std::ldexp(1.0, e);
    while (std::floor(origin[a] / ga) * ga != origin[a]) ga /= 2;
    g = std::min(g, ga);
  }
  int d = 0;
  while (d < kCoordinateBits) {
    const double h = std::ldexp(side, -(d + 1));
    if (h < DBL_MIN || std::ldexp(m, -53) > std::min(g, h)) break;
    ++d;
  }
  return d;
}

template <int Dim>
void Orthtree<Dim>::init_root(const Point& origin, double side, const OrthtreeParams& params) {
  if (params.capacity == 0)
    throw ParameterError("capacity must be at least 1 (got 0)");
  if (params.max_depth < 0)
    throw ParameterError("max_depth must be >= 0 (got " + std::to_string(params.max_depth) +
                         ")");
  const int rep = max_representable_depth(origin, side);
  if (params.max_depth > rep)
    throw ParameterError("max_depth " + std::to_string(params.max_depth) +
                         " cannot be represented: for the root cube at " + to_string<Dim>(origin) +
                         " with side " + to_string<1>({side}) +
                         ", split planes below depth " + std::to_string(rep) +
                         " are not exact doubles (use max_depth " + std::to_string(rep) +
                         " or less)");
  origin_ = origin;
  side_ = side;
  params_ = params;
  nodes_.clear();
  nodes_.append(1, Node{});
  free_blocks_.clear();
}

// ---- construction ------------------------------------------------------------------------

template <int Dim>
Orthtree<Dim> Orthtree<Dim>::build(std::span<const Point> points, const OrthtreeParams& params) {
  if (points.empty()) throw InputError("empty point set: there is nothing to build a tree of");
  Box<Dim> bbox{points[0], points[0]};
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool finite = true;
    for (int a = 0; a < Dim; ++a) {
      const double x = points[i][a];
      finite = finite && std::isfinite(x);
      bbox.lo[a] = std::min(bbox.lo[a], x);
      bbox.hi[a] = std::max(bbox.hi[a], x);
    }
    if (!finite)
      throw InputError("point " + std::to_string(i) + " (0-based) has a non-finite coordinate " +
                       to_string<Dim>(points[i]));
  }
  if (points.size() >= 2 && bbox.lo == bbox.hi)
    throw InputError("all " + std::to_string(points.size()) + " points are identical at " +
                     to_string<Dim>(bbox.lo) + ": their bounding box is a single point");
  if (points.size() >= kNoPoint) throw InputError("too many points (at most 2^32 - 2)");
  auto [o, s] = root_cube_for(bbox);
  Orthtree t;
  t.init_root(o, s, params);
  t.build_points(points);  // every point is finite and inside the cube: checked above
  return t;
}

template <int Dim>
Orthtree<Dim> Orthtree<Dim>::build(std::span<const Point> points, const Point& origin, double side,
                                   const OrthtreeParams& params) {
  int e = 0;
  if (!(side > 0) || !std::isfinite(side) || std::frexp(side, &e) != 0.5)
    throw ParameterError("root side must be a positive power of two (got " +
                         to_string<1>({side}) + ")");
  for (int a = 0; a < Dim; ++a)
    if (!std::isfinite(origin[a]))
      throw ParameterError("root origin " + to_string<Dim>(origin) + " is not finite");
  if (points.size() >= kNoPoint) throw InputError("too many points (at most 2^32 - 2)");
  Orthtree t;
  t.init_root(origin, side, params);
  const Box<Dim> root_box = t.cell(0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!is_finite<Dim>(points[i]))
      throw InputError("point " + std::to_string(i) + " (0-based) has a non-finite coordinate " +
                       to_string<Dim>(points[i]));
    if (!root_box.contains(points[i]))
      throw InputError("point " + std::to_string(i) + " (0-based) at " + to_string<Dim>(points[i]) +
                       " lies outside the root cube");
  }
  t.build_points(points);
  return t;
}

template <int Dim>
std::uint64_t Orthtree<Dim>::sub_index(double x, double lo, double h, double inv_h,
                                       std::uint64_t n) {
  double t = std::ceil((x - lo) * inv_h) - 1.0;  // on a plane j -> j - 1 (the low side)
  std::int64_t i = t < 0 ? 0 : static_cast<std::int64_t>(t);
  if (i >= static_cast<std::int64_t>(n)) i = static_cast<std::int64_t>(n) - 1;
  // The subtraction may round x onto a plane; one exact comparison on each side repairs it.
  if (i > 0 && x <= lo + static_cast<double>(i) * h)
    --i;
  else if (i + 1 < static_cast<std::int64_t>(n) && x > lo + static_cast<double>(i + 1) * h)
    ++i;
  return static_cast<std::uint64_t>(i);
}

/// The radix-sort construction (see the file comment). Holds the two item buffers and the
/// per-item bucket scratch; recursion depth is at most max_depth.
struct OrthtreeBuilder {
  template <int Dim>
  struct Run {
    using Tree = Orthtree<Dim>;
    using Item = typename Tree::Item;
    Tree& t;
    std::vector<Item> buf[2];
    std::vector<std::uint16_t> bucket;
    std::uint64_t placed = 0, next_report = 0;
    static constexpr int kLevelsPerPass = Dim == 2 ? 4 : 3;
    static constexpr std::size_t kMultiLevelMin = 2048;  // smaller cells: one level per pass
    using Offsets = std::array<std::uint32_t, (std::size_t(1) << (kLevelsPerPass * Dim)) + 1>;

    void make_leaf(NodeId n, int which, std::size_t begin, std::size_t count) {
      auto& nd = t.nodes_[n];
      nd.count = static_cast<std::uint32_t>(count);
      nd.first_point = count ? buf[which][begin].id : kNoPoint;
      for (std::size_t i = 0; i < count; ++i) {
        PointId id = buf[which][begin + i].id;
        t.link_[id].leaf = n;
        t.link_[id].next = i + 1 < count ? buf[which][begin + i + 1].id : kNoPoint;
      }
      placed += count;
      if (t.params_.progress && placed >= next_report) {
        t.params_.progress({"tree", placed, t.points_.size()});
        next_report = placed + (1u << 18);
      }
    }

    // Builds the subtree of node n whose points are buf[which][begin, begin + count).
    void build(NodeId n, int which, std::size_t begin, std::size_t count) {
      const int level = t.nodes_[n].level;
      t.nodes_[n].count = static_cast<std::uint32_t>(count);
      if (count <= t.params_.capacity || level >= t.params_.max_depth) {
        make_leaf(n, which, begin, count);
        return;
      }
      const int levels = count >= kMultiLevelMin
                             ? std::min(kLevelsPerPass, t.params_.max_depth - level)
                             : 1;
      const std::size_t nb = std::size_t(1) << (levels * Dim);
      const std::uint64_t per_axis = std::uint64_t(1) << levels;
      const double h = t.side(level + levels);
      const double inv_h = 1.0 / h;  // exact: h is a power of two
      typename Tree::Point lo;
      for (int a = 0; a < Dim; ++a)
        lo[a] = t.origin_[a] + static_cast<double>(t.nodes_[n].coord[a]) * t.side(level);
      static constexpr SpreadTable<Dim> spread;
      Offsets offset;
      std::fill(offset.begin(), offset.begin() + nb + 1, 0u);
      const Item* src = buf[which].data() + begin;
      std::uint16_t* bk = bucket.data() + begin;
      for (std::size_t i = 0; i < count; ++i) {
        std::uint32_t code = 0;
        for (int a = 0; a < Dim; ++a)
          code |= spread.t[Tree::sub_index(src[i].p[a], lo[a], h, inv_h, per_axis)] << a;
        bk[i] = static_cast<std::uint16_t>(code);
        ++offset[code + 1];
      }
      for (std::size_t b = 0; b < nb; ++b) offset[b + 1] += offset[b];
      Item* dst = buf[1 - which].data() + begin;
      {
        Offsets pos;
        std::copy(offset.begin(), offset.begin() + nb, pos.begin());
        for (std::size_t i = 0; i < count; ++i) dst[pos[bk[i]]++] = src[i];
      }
      emit(n, 1 - which, begin, offset, 0, nb, levels);
    }

    // Creates the part of the L-level subtree below node m that covers buckets [b0, b1).
    void emit(NodeId m, int which, std::size_t begin, const Offsets& offset,
              std::size_t b0, std::size_t b1, int levels_left) {
      const std::size_t count = offset[b1] - offset[b0];
      if (levels_left == 0) {
        build(m, which, begin + offset[b0], count);
        return;
      }
      t.nodes_[m].count = static_cast<std::uint32_t>(count);
      if (count <= t.params_.capacity || t.nodes_[m].level >= t.params_.max_depth) {
        make_leaf(m, which, begin + offset[b0], count);
        return;
      }
      const NodeId c = t.alloc_children(m);
      const std::size_t stride = (b1 - b0) / Tree::kChildren;
      for (int s = 0; s < Tree::kChildren; ++s)
        emit(c + s, which, begin, offset, b0 + s * stride, b0 + (s + 1) * stride, levels_left - 1);
    }
  };

  /// The fast path: every point is quantised once, exactly, to its cell at level Q (the deepest
  /// level a 64-bit Morton key holds: 31 in 2D, 21 in 3D); the cell of any level l <= Q is then
  /// the key's top Dim * l bits (level-Q cells nest in level-l cells, so the tie rule carries
  /// over). The radix passes move 16-byte (key, id) pairs instead of points. Subtrees that need
  /// to go below level Q continue in Run (double comparisons against the planes).
  template <int Dim>
  struct KeyRun {
    using Tree = Orthtree<Dim>;
    using Item = typename Tree::Item;
    struct Key {
      std::uint64_t key;
      PointId id;
    };
    static constexpr int kQ = Dim == 2 ? 31 : 21;
    static constexpr int kLevelsPerPass = Dim == 2 ? 4 : 3;
    static constexpr std::size_t kMultiLevelMin = 2048;
    using Offsets = std::array<std::uint32_t, (std::size_t(1) << (kLevelsPerPass * Dim)) + 1>;
    Tree& t;
    int q;  // quantisation level: min(kQ, max_depth)
    std::vector<Key> buf[2];
    std::uint64_t placed = 0, next_report = 0;

    // Bit b of v goes to bit b * Dim (a byte at a time).
    static std::uint64_t spread(std::uint64_t v) {
      static constexpr auto table = [] {
        std::array<std::uint64_t, 256> tb{};
        for (std::uint64_t x = 0; x < 256; ++x)
          for (int b = 0; b < 8; ++b) tb[x] |= ((x >> b) & 1) << (b * Dim);
        return tb;
      }();
      std::uint64_t r = 0;
      for (int byte = 0; byte * 8 < kQ; ++byte)
        r |= table[(v >> (8 * byte)) & 0xff] << (8 * byte * Dim);
      return r;
    }

    void quantise(std::span<const typename Tree::Point> points) {
      const std::size_t n = points.size();
      const double h = t.side(q);
      const double inv_h = 1.0 / h;
      const std::uint64_t cells = std::uint64_t(1) << q;
      buf[0].resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t key = 0;
        for (int a = 0; a < Dim; ++a)
          key |= spread(Tree::sub_index(points[i][a], t.origin_[a], h, inv_h, cells)) << a;
        buf[0][i] = Key{key, static_cast<PointId>(i)};
      }
    }

    void make_leaf(NodeId n, int which, std::size_t begin, std::size_t count) {
      auto& nd = t.nodes_[n];
      nd.count = static_cast<std::uint32_t>(count);
      const Key* k = buf[which].data() + begin;
      nd.first_point = count ? k[0].id : kNoPoint;
      for (std::size_t i = 0; i < count; ++i) {
        t.link_[k[i].id] = {i + 1 < count ? k[i + 1].id : kNoPoint, n};
      }
      placed += count;
      if (t.params_.progress && placed >= next_report) {
        t.params_.progress({"tree", placed, t.points_.size()});
        next_report = placed + (1u << 20);
      }
    }

    void build(NodeId n, int which, std::size_t begin, std::size_t count) {
      const int level = t.nodes_[n].level;
      t.nodes_[n].count = static_cast<std::uint32_t>(count);
      if (count <= t.params_.capacity || level >= t.params_.max_depth) {
        make_leaf(n, which, begin, count);
        return;
      }
      if (level >= q) {  // deeper than the keys reach: continue with coordinates
        Run<Dim> deep{t, {}, {}, placed, next_report};
        deep.buf[0].resize(count);
        deep.buf[1].resize(count);
        deep.bucket.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
          const PointId id = buf[which][begin + i].id;
          deep.buf[0][i] = Item{t.points_[id], id};
        }
        deep.build(n, 0, 0, count);
        placed = deep.placed;
        next_report = deep.next_report;
        return;
      }
      const int levels =
          count >= kMultiLevelMin ? std::min({kLevelsPerPass, t.params_.max_depth - level, q - level})
                                  : 1;
      const std::size_t nb = std::size_t(1) << (levels * Dim);
      const int shift = Dim * (q - level - levels);
      const std::uint64_t mask = nb - 1;
      Offsets offset;
      std::fill(offset.begin(), offset.begin() + nb + 1, 0u);
      const Key* src = buf[which].data() + begin;
      for (std::size_t i = 0; i < count; ++i) ++offset[((src[i].key >> shift) & mask) + 1];
      for (std::size_t b = 0; b < nb; ++b) offset[b + 1] += offset[b];
      Key* dst = buf[1 - which].data() + begin;
      {
        Offsets pos;
        std::copy(offset.begin(), offset.begin() + nb, pos.begin());
        for (std::size_t i = 0; i < count; ++i) dst[pos[(src[i].key >> shift) & mask]++] = src[i];
      }
      emit(n, 1 - which, begin, offset, 0, nb, levels);
    }

    void emit(NodeId m, int which, std::size_t begin, const Offsets& offset, std::size_t b0,
              std::size_t b1, int levels_left) {
      const std::size_t count = offset[b1] - offset[b0];
      if (levels_left == 0) {
        build(m, which, begin + offset[b0], count);
        return;
      }
      t.nodes_[m].count = static_cast<std::uint32_t>(count);
      if (count <= t.params_.capacity || t.nodes_[m].level >= t.params_.max_depth) {
        make_leaf(m, which, begin + offset[b0], count);
        return;
      }
      const NodeId c = t.alloc_children(m);
      const std::size_t stride = (b1 - b0) / Tree::kChildren;
      for (int s = 0; s < Tree::kChildren; ++s)
        emit(c + s, which, begin, offset, b0 + s * stride, b0 + (s + 1) * stride, levels_left - 1);
    }
  };
};

template <int Dim>
void Orthtree<Dim>::build_points(std::span<const Point> points) {
  const std::size_t n = points.size();
  points_.assign(points.begin(), points.end());
  link_.assign(n, Link{});
  size_ = n;
  OrthtreeBuilder::KeyRun<Dim> run{*this, std::min(params_.max_depth, OrthtreeBuilder::KeyRun<Dim>::kQ), {}, 0, 0};
  run.quantise(points);
  if (n > params_.capacity && params_.max_depth > 0) run.buf[1].resize(n);
  run.build(0, 0, 0, n);
  if (params_.progress) params_.progress({"tree", n, n});
}

// ---- structure and geometry ----------------------------------------------------------------

template <int Dim>
std::size_t Orthtree<Dim>::leaf_count() const {
  std::size_t c = 0;
  for_each_leaf([&](NodeId) { ++c; });
  return c;
}

template <int Dim>
int Orthtree<Dim>::depth() const {
  int d = 0;
  for_each_leaf([&](NodeId n) { d = std::max<int>(d, nodes_[n].level); });
  return d;
}

template <int Dim>
double Orthtree<Dim>::side(int level) const {
  return std::ldexp(side_, -level);
}

template <int Dim>
Box<Dim> Orthtree<Dim>::cell(NodeId n) const {
  const Node& nd = nodes_[n];
  const double h = side(nd.level);
  Box<Dim> b;
  for (int a = 0; a < Dim; ++a) {
    b.lo[a] = origin_[a] + static_cast<double>(nd.coord[a]) * h;
    b.hi[a] = b.lo[a] + h;
  }
  return b;
}

template <int Dim>
int Orthtree<Dim>::child_slot(NodeId n, const Point& p) const {
  const Node& nd = nodes_[n];
  const double hc = side(nd.level + 1);
  int s = 0;
  for (int a = 0; a < Dim; ++a) {
    const double mid = origin_[a] + static_cast<double>(2 * nd.coord[a] + 1) * hc;
    if (p[a] > mid) s |= 1 << a;
  }
  return s;
}

template <int Dim>
bool Orthtree<Dim>::cell_contains(NodeId n, const Point& p) const {
  const Box<Dim> b = cell(n);
  for (int a = 0; a < Dim; ++a) {
    const bool low_ok = nodes_[n].coord[a] == 0 ? p[a] >= b.lo[a] : p[a] > b.lo[a];
    if (!low_ok || !(p[a] <= b.hi[a])) return false;
  }
  return true;
}

template <int Dim>
NodeId Orthtree<Dim>::locate(const Point& p) const {
  if (nodes_.empty() || !is_finite<Dim>(p) || !cell(0).contains(p)) return kNoNode;
  NodeId n = 0;
  while (!nodes_[n].is_leaf()) n = child(n, child_slot(n, p));
  return n;
}

// ---- dynamic updates ---------------------------------------------------------------------

template <int Dim>
NodeId Orthtree<Dim>::alloc_children(NodeId parent) {
  NodeId b;
  if (!free_blocks_.empty()) {
    b = free_blocks_.back();
    free_blocks_.pop_back();
  } else {
    if (nodes_.size() + kChildren >= kNoNode) throw Error("orthtree node storage exhausted");
    b = static_cast<NodeId>(nodes_.size());
    nodes_.append(kChildren, Node{});
  }
  const Node p = nodes_[parent];
  for (int s = 0; s < kChildren; ++s) {
    Node& c = nodes_[b + s];
    c = Node{};
    c.parent = parent;
    c.level = static_cast<std::uint8_t>(p.level + 1);
    c.slot = static_cast<std::uint8_t>(s);
    for (int a = 0; a < Dim; ++a) c.coord[a] = 2 * p.coord[a] + ((s >> a) & 1);
  }
  nodes_[parent].first_child = b;
  return b;
}

template <int Dim>
void Orthtree<Dim>::free_children(NodeId parent) {
  const NodeId b = nodes_[parent].first_child;
  for (int s = 0; s < kChildren; ++s) nodes_[b + s] = Node{};
  free_blocks_.push_back(b);
  nodes_[parent].first_child = kNoNode;
}

template <int Dim>
NodeId Orthtree<Dim>::split(NodeId n) {
  PointId head = nodes_[n].first_point;
  const NodeId c = alloc_children(n);
  PointId tail[kChildren];
  std::fill(std::begin(tail), std::end(tail), kNoPoint);
  for (PointId i = head; i != kNoPoint;) {
    const PointId next = link_[i].next;
    const int s = child_slot(n, points_[i]);
    Node& ch = nodes_[c + s];
    link_[i].next = kNoPoint;
    if (tail[s] == kNoPoint)
      ch.first_point = i;
    else
      link_[tail[s]].next = i;
    tail[s] = i;
    ++ch.count;
    link_[i].leaf = c + s;
    i = next;
  }
  nodes_[n].first_point = kNoPoint;
  return c;
}

template <int Dim>
PointId Orthtree<Dim>::insert(const Point& p) {
  if (nodes_.empty()) throw InputError("insert into an empty tree: build it first");
  if (!is_finite<Dim>(p))
    throw InputError("cannot insert point with a non-finite coordinate " + to_string<Dim>(p));
  if (!cell(0).contains(p))
    throw InputError("cannot insert point " + to_string<Dim>(p) +
                     ": it lies outside the root cube (the root does not grow; rebuild with a "
                     "larger root)");
  if (points_.size() + 1 >= kNoPoint) throw InputError("too many points (at most 2^32 - 2)");
  const PointId id = static_cast<PointId>(points_.size());
  NodeId leaf = locate(p);
  points_.push_back(p);
  link_.push_back({nodes_[leaf].first_point, leaf});
  nodes_[leaf].first_point = id;
  ++size_;
  for (NodeId m = leaf; m != kNoNode; m = nodes_[m].parent) ++nodes_[m].count;
  // At most one child can overflow after a split: the one that received all k + 1 points.
  while (nodes_[leaf].count > params_.capacity && nodes_[leaf].level < params_.max_depth) {
    split(leaf);
    leaf = link_[id].leaf;
  }
  return id;
}

template <int Dim>
void Orthtree<Dim>::merge(NodeId n) {
  const NodeId c = nodes_[n].first_child;
  PointId head = kNoPoint;
  for (int s = kChildren - 1; s >= 0; --s) {
    PointId i = nodes_[c + s].first_point;
    while (i != kNoPoint) {
      const PointId next = link_[i].next;
      link_[i].next = head;
      head = i;
      link_[i].leaf = n;
      i = next;
    }
  }
  free_children(n);
  nodes_[n].first_point = head;
}

template <int Dim>
void Orthtree<Dim>::remove(PointId i) {
  if (!is_live(i))
    throw InputError("cannot remove point " + std::to_string(i) +
                     ": no such point (never inserted or already removed)");
  const NodeId leaf = link_[i].leaf;
  PointId* link = &nodes_[leaf].first_point;
  while (*link != i) link = &link_[*link].next;
  *link = link_[i].next;
  link_[i].next = kNoPoint;
  link_[i].leaf = kNoNode;
  --size_;
  for (NodeId m = leaf; m != kNoNode; m = nodes_[m].parent) --nodes_[m].count;
  for (NodeId m = nodes_[leaf].parent; m != kNoNode; m = nodes_[m].parent) {
    if (nodes_[m].count > params_.capacity) break;
    bool all_leaves = true;
    for (int s = 0; s < kChildren; ++s) all_leaves = all_leaves && is_leaf(child(m, s));
    if (!all_leaves) break;
    merge(m);
  }
}

template class Orthtree<2>;
template class Orthtree<3>;

}  // namespace treemesh::tree
