// treemesh-bench: treemesh's octree against CGAL's Orthtree, measured in the same process.
//
// Usage: treemesh-bench <subcommand> [--quick] [--n N] [--capacity K]
//                                    [--dist uniform|clustered] [--repeat R]
//
// Output: one JSON object per case and line on stdout (progress notes go to stderr). Every line
// has "case" (e.g. "tree/uniform/n=10000000/k=10"), "n", "capacity", "ours_s", "peer", "peer_s",
// "ratio" (= peer_s / ours_s, so > 1 means we are faster), and node/leaf counts of both trees.
//
// What is measured
// ----------------
//   tree     ours: treemesh::tree::Octree::build(points, {capacity, max_depth 32}), which includes
//            input checks, the bounding box, copying the points and the subdivision.
//            peer: "CGAL Orthtree refine": the CGAL::Octree constructor (bounding box, root) plus
//            refine(32, capacity). CGAL partitions the caller's point vector in place, so each
//            repeat gets a fresh copy of the points, made before the clock starts.
//   linear   ours: treemesh::tree::LinearOctree::build(points, {capacity, max_depth 21}) with
//            threads 1 ("ours_s") and 2 ("ours_2threads_s"): input checks, bounding box, keys,
//            sort, leaves. peer: CGAL Orthtree constructor + refine(21, capacity), as in `tree`
//            but at depth 21 (the linear tree's 63-bit keys). "same_as_pointer_tree": the
//            leaves equal Octree::build's at the same depth (tree::same_leaves, untimed).
//   balance  ours: treemesh::tree::balance(tree, {BalanceKind::face}) (default algorithm: ripple)
//            on a tree built (untimed) as in `tree` but at max depth 21, as every tree of this
//            subcommand (the linear tree's 63-bit keys; "max_depth" says 21), so that all
//            balance the same tree; "ours_octants_per_s" = leaves after
//            balancing / ours_s; "ours_worklist_s" is the lecture's worklist algorithm on the
//            same tree (same result).
//            peer: "CGAL Orthtree grade": grade() (2:1 across faces, the same definition) on a
//            tree freshly constructed and refined (untimed) for each repeat.
//            "ours_linear_s": treemesh::tree::balance(LinearOctree, points, {face})
//            (linear_balance.h) on the linear tree of the same points at depth 21 (built
//            untimed), its result included (leaves and the points moved into them);
//            "linear_ratio" = peer_s / ours_linear_s; "linear_trees_match": its leaf counts
//            before and after equal the pointer tree's.
//            "p4est_s": p8est_balance(P8EST_CONNECT_FACE) of Debian's p4est on one rank, on a
//            forest of one tree whose leaves are the linear tree's (built untimed with
//            p8est_build, copied untimed per repeat; no points: p4est has none);
//            "linear_vs_p4est_ratio" = p4est_s / ours_linear_on_p4est_tree_s (> 1: ours is
//            faster). p8est octants go to level 18: when the linear tree is deeper, both run on
//            the tree of the same points at depth 18 ("p4est_tree_max_depth"); otherwise
//            ours_linear_on_p4est_tree_s = ours_linear_s. Null when the bench was built without
//            p4est ("p4est" says why).
//   Every time is the best of R repeats (default 3, 1 with --quick), taken with
//   std::chrono::steady_clock; building inputs and destroying trees are never timed.
//
// Same logical tree on both sides
// -------------------------------
// CGAL uses Simple_cartesian<double> (plain doubles, like ours). Its root cube is the bounding
// box's centred cube scaled by `enlarge_ratio`, ours is the smallest aligned power-of-two cube;
// to make them coincide, every point set starts with the corners (0,0,0) and (1,1,1) of the unit
// cube (all other points lie inside it) and CGAL gets enlarge_ratio 1: both roots are then
// exactly [0,1]^3, all split planes are the same exact dyadic values, the max depth (32) and the
// bucket rule (split while > capacity points) agree. The trees can differ only for a point lying
// exactly on a split plane (ours sends it low, CGAL high), which random doubles practically never
// do; the counts of both are reported and "trees_match" says whether they agree (not asserted).
//
// Default case grid (3D): uniform points in the unit cube with n = 1M and 10M, and one clustered
// set (Gaussian mixture of 100 centres, sigma 1e-3) with n = 1M; capacity 1 and 10 each.
// --quick: n = 100k for both distributions (a few seconds, for CI smoke runs). --n, --capacity
// and --dist replace the respective axis of the grid. The RNG seed is fixed (kSeed).
//
// Exit codes: 0 success, 1 runtime failure, 2 usage error.
//
// Adding a subcommand: write `int run_xxx(const Options&)` and add it to kSubcommands.

#include <CGAL/Octree.h>
#include <CGAL/Simple_cartesian.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bench_p4est.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/linear_balance.h"
#include "treemesh/tree/linear_octree.h"
#include "treemesh/tree/linear_validate.h"
#include "treemesh/tree/orthtree.h"

int run_mesh2d_bench(bool quick, int repeats);  // bench_mesh2d.cpp
// Benchmarks on corpus files: `inputs` are the positional arguments (paths).
int run_mesh3d_bench(bool quick, int repeats, const std::vector<std::string>& inputs);  // bench_mesh3d.cpp
int run_index_bench(bool quick, int repeats, const std::vector<std::string>& inputs);   // bench_index.cpp
int run_points3d_bench(bool quick, int repeats, const std::vector<std::string>& inputs);  // bench_points3d.cpp
int run_whole_bench(bool quick, int repeats,
                    const std::vector<std::string>& inputs);  // bench_whole.cpp
int run_features_bench(bool quick, const std::vector<std::string>& inputs);  // bench_features.cpp

namespace {

using treemesh::tree::Octree;
using Point = Octree::Point;

using CgalKernel = CGAL::Simple_cartesian<double>;
using CgalPoint = CgalKernel::Point_3;
using CgalPoints = std::vector<CgalPoint>;
using CgalOctree = CGAL::Octree<CgalKernel, CgalPoints>;

constexpr std::uint64_t kSeed = 20240607;
constexpr int kMaxDepth = 32;              // both sides
constexpr int kLinearMaxDepth = 21;        // `linear`, both sides: the 63-bit Morton keys' depth
constexpr int kClusters = 100;             // clustered: number of Gaussian centres
constexpr double kSigma = 1e-3;            // clustered: standard deviation per axis
constexpr std::size_t kQuickN = 100'000;

// ---- options ------------------------------------------------------------------------------

/// A bad command line: reported on stderr with exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Dist { uniform, clustered };

std::string_view to_string(Dist d) { return d == Dist::uniform ? "uniform" : "clustered"; }

struct Options {
  bool quick = false;
  std::optional<std::size_t> n;
  std::optional<std::uint32_t> capacity;
  std::optional<Dist> dist;
  std::optional<int> repeat;
  std::vector<std::string> inputs;  // positional arguments (input files)
  int repeats() const { return repeat ? *repeat : quick ? 1 : 3; }
};

template <class T>
T parse_number(std::string_view opt, std::string_view s, T min, T max) {
  T v{};
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size() || v < min || v > max)
    throw UsageError(std::string(opt) + " expects an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + std::string(s) + "'");
  return v;
}

Options parse_options(std::span<char* const> args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= args.size()) throw UsageError(std::string(a) + " needs a value");
      return args[++i];
    };
    if (a == "--quick") {
      o.quick = true;
    } else if (a == "--n") {
      // At least the two pinned corners; at most what our 32-bit point ids hold.
      o.n = parse_number<std::size_t>(a, value(), 2, std::size_t{0xfffffffd});
    } else if (a == "--capacity") {
      o.capacity = parse_number<std::uint32_t>(a, value(), 1, 1u << 30);
    } else if (a == "--repeat") {
      o.repeat = parse_number<int>(a, value(), 1, 1000);
    } else if (a == "--dist") {
      const std::string_view v = value();
      if (v == "uniform") o.dist = Dist::uniform;
      else if (v == "clustered") o.dist = Dist::clustered;
      else throw UsageError("--dist expects uniform or clustered, got '" + std::string(v) + "'");
    } else if (!a.starts_with("--")) {
      o.inputs.emplace_back(a);
    } else {
      throw UsageError("unknown option '" + std::string(a) + "'");
    }
  }
  return o;
}

// ---- cases and inputs ---------------------------------------------------------------------

struct Case {
  Dist dist;
  std::size_t n;
  std::uint32_t capacity;
  std::string name(std::string_view subcommand) const {
    return std::string(subcommand) + "/" + std::string(to_string(dist)) + "/n=" +
           std::to_string(n) + "/k=" + std::to_string(capacity);
  }
};

/// The case grid of the options (see the top of the file), grouped by point set.
std::vector<Case> case_grid(const Options& o) {
  std::vector<Dist> dists{Dist::uniform, Dist::clustered};
  if (o.dist) dists = {*o.dist};
  std::vector<Case> out;
  for (Dist d : dists) {
    std::vector<std::size_t> ns;
    if (o.n) ns = {*o.n};
    else if (o.quick) ns = {kQuickN};
    else if (d == Dist::uniform) ns = {1'000'000, 10'000'000};
    else ns = {1'000'000};
    std::vector<std::uint32_t> caps{1, 10};
    if (o.capacity) caps = {*o.capacity};
    for (std::size_t n : ns)
      for (std::uint32_t k : caps) out.push_back({d, n, k});
  }
  return out;
}

/// n >= 2 points in the closed unit cube, the first two being its corners (see the top of the
/// file).
std::vector<Point> make_points(Dist dist, std::size_t n) {
  std::mt19937_64 rng(kSeed);
  std::vector<Point> pts;
  pts.reserve(n);
  pts.push_back({0.0, 0.0, 0.0});
  pts.push_back({1.0, 1.0, 1.0});
  if (dist == Dist::uniform) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    while (pts.size() < n) pts.push_back({u(rng), u(rng), u(rng)});  // braces: left to right
  } else {
    std::uniform_real_distribution<double> uc(0.05, 0.95);
    std::vector<Point> centres(kClusters);
    for (auto& c : centres) c = {uc(rng), uc(rng), uc(rng)};
    std::uniform_int_distribution<int> pick(0, kClusters - 1);
    std::normal_distribution<double> g(0.0, kSigma);
    while (pts.size() < n) {
      const Point& c = centres[pick(rng)];
      const Point p{c[0] + g(rng), c[1] + g(rng), c[2] + g(rng)};
      bool inside = true;  // rejection keeps the root cube at [0,1]^3 (practically never fires)
      for (double x : p) inside = inside && x >= 0.0 && x <= 1.0;
      if (inside) pts.push_back(p);
    }
  }
  return pts;
}

/// Generates each (dist, n) point set once while the grid walks through its capacities.
class PointCache {
 public:
  const std::vector<Point>& get(Dist dist, std::size_t n) {
    if (!points_ || dist_ != dist || n_ != n) {
      points_.reset();  // free the previous set first (10M points = 240 MB)
      points_ = make_points(dist, n);
      dist_ = dist;
      n_ = n;
    }
    return *points_;
  }

 private:
  std::optional<std::vector<Point>> points_;
  Dist dist_ = Dist::uniform;
  std::size_t n_ = 0;
};

CgalPoints to_cgal(const std::vector<Point>& pts) {
  CgalPoints out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.emplace_back(p[0], p[1], p[2]);
  return out;
}

// ---- measuring ----------------------------------------------------------------------------

class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

struct Counts {
  std::size_t nodes = 0;
  std::size_t leaves = 0;
  std::size_t depth = 0;
  bool operator==(const Counts&) const = default;
};

Counts counts_of(const Octree& t) {
  return {t.node_count(), t.leaf_count(), static_cast<std::size_t>(t.depth())};
}

Counts counts_of(const CgalOctree& t) {
  Counts c;
  for (const auto& node : t.traverse<CGAL::Orthtrees::Preorder_traversal>()) {
    ++c.nodes;
    if (node.is_leaf()) ++c.leaves;
  }
  c.depth = t.depth();
  return c;
}

treemesh::tree::OrthtreeParams tree_params(std::uint32_t capacity, int max_depth = kMaxDepth) {
  treemesh::tree::OrthtreeParams p;
  p.capacity = capacity;
  p.max_depth = max_depth;
  return p;
}

/// CGAL's enlarge_ratio: 1 makes its root the bounding cube of the points, here [0,1]^3.
constexpr double kCgalEnlargeRatio = 1.0;

// ---- output -------------------------------------------------------------------------------

/// One JSON object, keys in insertion order, printed as one line.
class JsonLine {
 public:
  JsonLine& str(std::string_view key, std::string_view v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    return raw(key, s + "\"");
  }
  JsonLine& num(std::string_view key, double v) {
    if (!std::isfinite(v)) return raw(key, "null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return raw(key, buf);
  }
  JsonLine& integer(std::string_view key, std::uint64_t v) { return raw(key, std::to_string(v)); }
  JsonLine& boolean(std::string_view key, bool v) { return raw(key, v ? "true" : "false"); }
  void print() const {
    std::printf("{%s}\n", body_.c_str());
    std::fflush(stdout);
  }

 private:
  JsonLine& raw(std::string_view key, const std::string& v) {
    if (!body_.empty()) body_ += ", ";
    body_ += '"';
    body_ += key;
    body_ += "\": ";
    body_ += v;
    return *this;
  }
  std::string body_;
};

/// The keys every subcommand prints first.
JsonLine case_header(std::string_view subcommand, const Case& c, int repeats,
                     int max_depth = kMaxDepth) {
  JsonLine j;
  j.str("case", c.name(subcommand))
      .integer("n", c.n)
      .integer("capacity", c.capacity)
      .str("dist", to_string(c.dist))
      .integer("max_depth", static_cast<std::uint64_t>(max_depth))
      .integer("repeat", static_cast<std::uint64_t>(repeats));
  return j;
}

void note(const std::string& what) {
  std::fprintf(stderr, "treemesh-bench: %s\n", what.c_str());
  std::fflush(stderr);
}

// ---- subcommands --------------------------------------------------------------------------

/// Best of `repeats` CGAL constructions + refine(depth, capacity), each on a fresh copy of the
/// points (untimed); the counts of the first.
double time_cgal_refine(const std::vector<Point>& pts, int depth, std::uint32_t capacity,
                        int repeats, Counts& counts) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    CgalPoints cp = to_cgal(pts);
    Stopwatch sw;
    CgalOctree t(cp, {}, kCgalEnlargeRatio);  // references (and reorders) cp
    t.refine(depth, capacity);
    best = std::min(best, sw.seconds());
    if (r == 0) counts = counts_of(t);
  }
  return best;
}

/// `tree`: building the octree.
int run_tree(const Options& opt) {
  const int repeats = opt.repeats();
  PointCache cache;
  for (const Case& c : case_grid(opt)) {
    const auto& pts = cache.get(c.dist, c.n);
    note(c.name("tree"));

    double ours_s = std::numeric_limits<double>::infinity();
    Counts ours;
    for (int r = 0; r < repeats; ++r) {
      Stopwatch sw;
      const Octree t = Octree::build(pts, tree_params(c.capacity));
      ours_s = std::min(ours_s, sw.seconds());
      if (r == 0) ours = counts_of(t);
    }

    Counts peer;
    const double peer_s = time_cgal_refine(pts, kMaxDepth, c.capacity, repeats, peer);

    case_header("tree", c, repeats)
        .num("ours_s", ours_s)
        .str("peer", "CGAL Orthtree refine")
        .num("peer_s", peer_s)
        .num("ratio", peer_s / ours_s)
        .integer("ours_nodes", ours.nodes)
        .integer("peer_nodes", peer.nodes)
        .integer("ours_leaves", ours.leaves)
        .integer("peer_leaves", peer.leaves)
        .integer("ours_depth", ours.depth)
        .integer("peer_depth", peer.depth)
        .boolean("trees_match", ours == peer)
        .print();
  }
  return 0;
}

/// `balance`: 2:1 face balance of an already built octree.
int run_balance(const Options& opt) {
  const int repeats = opt.repeats();
  PointCache cache;
  for (const Case& c : case_grid(opt)) {
    const auto& pts = cache.get(c.dist, c.n);
    note(c.name("balance"));

    double ours_s = std::numeric_limits<double>::infinity();
    Counts ours, ours_before;
    std::size_t ours_splits = 0;
    for (int r = 0; r < repeats; ++r) {
      Octree t = Octree::build(pts, tree_params(c.capacity, kLinearMaxDepth));
      if (r == 0) ours_before = counts_of(t);
      treemesh::tree::BalanceParams bp;
      bp.kind = treemesh::tree::BalanceKind::face;
      Stopwatch sw;
      const auto st = treemesh::tree::balance(t, bp);
      ours_s = std::min(ours_s, sw.seconds());
      if (r == 0) {
        ours = counts_of(t);
        ours_splits = st.splits;
      }
    }

    // The lecture's worklist algorithm, for comparison (same result, see balance.h).
    double worklist_s = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r) {
      Octree t = Octree::build(pts, tree_params(c.capacity, kLinearMaxDepth));
      treemesh::tree::BalanceParams bp;
      bp.kind = treemesh::tree::BalanceKind::face;
      bp.algorithm = treemesh::tree::BalanceAlgorithm::worklist;
      Stopwatch sw;
      treemesh::tree::balance(t, bp);
      worklist_s = std::min(worklist_s, sw.seconds());
    }

    double peer_s = std::numeric_limits<double>::infinity();
    Counts peer, peer_before;
    for (int r = 0; r < repeats; ++r) {
      CgalPoints cp = to_cgal(pts);
      CgalOctree t(cp, {}, kCgalEnlargeRatio);  // references (and reorders) cp
      t.refine(kLinearMaxDepth, c.capacity);
      if (r == 0) peer_before = counts_of(t);
      Stopwatch sw;
      t.grade();
      peer_s = std::min(peer_s, sw.seconds());
      if (r == 0) peer = counts_of(t);
    }

    // The linear octree's balance (linear_balance.h) on the linear tree of the same points at
    // depth 21 (the same leaves as the pointer tree's unless a leaf would be deeper than 21).
    treemesh::tree::LinearOrthtreeParams lp;
    lp.capacity = c.capacity;
    lp.max_depth = kLinearMaxDepth;
    const auto lin = treemesh::tree::LinearOctree::build(pts, lp);
    auto time_linear = [&](const treemesh::tree::LinearOctree& t, std::size_t& leaves) {
      double best = std::numeric_limits<double>::infinity();
      for (int r = 0; r < repeats; ++r) {
        Stopwatch sw;
        const auto b = treemesh::tree::balance<3>(t, pts, {treemesh::tree::BalanceKind::face});
        best = std::min(best, sw.seconds());
        leaves = b.leaf_count();
      }
      return best;
    };
    std::size_t linear_leaves = 0;
    const double linear_s = time_linear(lin, linear_leaves);

    // p4est's balance of the same leaves (bench_p4est.cpp). Its octants go to level 18 only:
    // for a deeper tree both balance the tree of the same points at that depth instead.
    int p4_depth = kLinearMaxDepth;
    std::optional<treemesh::tree::LinearOctree> shallow;
    const treemesh::tree::LinearOctree* p4_tree = &lin;
    double linear_p4_s = linear_s;
    std::size_t linear_p4_leaves = linear_leaves;
    if (p4est_max_level() > 0 && lin.depth() > p4est_max_level()) {
      lp.max_depth = p4_depth = p4est_max_level();
      shallow = treemesh::tree::LinearOctree::build(pts, lp);
      p4_tree = &*shallow;
      linear_p4_s = time_linear(*shallow, linear_p4_leaves);
    }
    const P4estBalance p4 = time_p4est_balance(*p4_tree, repeats);
    const double p4est_s = p4.available ? p4.seconds : std::nan("");

    case_header("balance", c, repeats, kLinearMaxDepth)
        .num("ours_s", ours_s)
        .str("peer", "CGAL Orthtree grade")
        .num("peer_s", peer_s)
        .num("ratio", peer_s / ours_s)
        .integer("ours_nodes_before", ours_before.nodes)
        .integer("peer_nodes_before", peer_before.nodes)
        .integer("ours_nodes", ours.nodes)
        .integer("peer_nodes", peer.nodes)
        .integer("ours_leaves", ours.leaves)
        .integer("peer_leaves", peer.leaves)
        .integer("ours_depth", ours.depth)
        .integer("peer_depth", peer.depth)
        .integer("ours_splits", ours_splits)
        .num("ours_worklist_s", worklist_s)
        .num("worklist_ratio", peer_s / worklist_s)
        .num("ours_octants_per_s", static_cast<double>(ours.leaves) / ours_s)
        .num("peer_octants_per_s", static_cast<double>(peer.leaves) / peer_s)
        .boolean("trees_match", ours == peer && ours_before == peer_before)
        .num("ours_linear_s", linear_s)
        .num("linear_ratio", peer_s / linear_s)
        .num("linear_octants_per_s", static_cast<double>(linear_leaves) / linear_s)
        .integer("linear_leaves_before", lin.leaf_count())
        .integer("linear_leaves", linear_leaves)
        .boolean("linear_trees_match",
                 lin.leaf_count() == ours_before.leaves && linear_leaves == ours.leaves)
        .str("p4est", p4.note)
        .integer("p4est_tree_max_depth", static_cast<std::uint64_t>(p4_depth))
        .num("ours_linear_on_p4est_tree_s", linear_p4_s)
        .num("p4est_s", p4est_s)
        .num("linear_vs_p4est_ratio", p4est_s / linear_p4_s)
        .num("p4est_octants_per_s", static_cast<double>(p4.leaves_after) / p4est_s)
        .integer("p4est_leaves_before", p4.leaves_before)
        .integer("p4est_leaves", p4.leaves_after)
        .boolean("p4est_balance_checked", p4.balanced_checked)
        .boolean("p4est_balanced", p4.balanced)
        .boolean("p4est_trees_match", p4.available && p4.leaves_before == p4_tree->leaf_count() &&
                                          p4.leaves_after == linear_p4_leaves)
        .print();
  }
  return 0;
}

/// `linear`: the linear octree's build (linear_octree.h), serial and on 2 threads.
int run_linear(const Options& opt) {
  using treemesh::tree::LinearOctree;
  const int repeats = opt.repeats();
  PointCache cache;
  for (const Case& c : case_grid(opt)) {
    const auto& pts = cache.get(c.dist, c.n);
    note(c.name("linear"));
    treemesh::tree::LinearOrthtreeParams lp;
    lp.capacity = c.capacity;
    lp.max_depth = kLinearMaxDepth;
    auto time_ours = [&](int threads, Counts& counts) {
      lp.threads = threads;
      double best = std::numeric_limits<double>::infinity();
      for (int r = 0; r < repeats; ++r) {
        Stopwatch sw;
        const LinearOctree t = LinearOctree::build(pts, lp);
        best = std::min(best, sw.seconds());
        counts = {0, t.leaf_count(), static_cast<std::size_t>(t.depth())};
      }
      return best;
    };
    Counts ours, ours2;
    const double ours_s = time_ours(1, ours);
    const double ours2_s = time_ours(2, ours2);

    Counts peer;
    const double peer_s = time_cgal_refine(pts, kLinearMaxDepth, c.capacity, repeats, peer);

    // Untimed: the same leaves as the pointer tree of the same depth (the tests' oracle).
    bool same_as_pointer = false;
    {
      lp.threads = 1;
      const LinearOctree lin = LinearOctree::build(pts, lp);
      treemesh::tree::OrthtreeParams op;
      op.capacity = c.capacity;
      op.max_depth = kLinearMaxDepth;
      same_as_pointer = static_cast<bool>(same_leaves(lin, Octree::build(pts, op)));
    }
    const double n = static_cast<double>(c.n);
    case_header("linear", c, repeats)
        .integer("linear_max_depth", kLinearMaxDepth)
        .num("ours_s", ours_s)
        .num("ours_2threads_s", ours2_s)
        .str("peer", "CGAL Orthtree refine")
        .num("peer_s", peer_s)
        .num("ratio", peer_s / ours_s)
        .num("ratio_2threads", peer_s / ours2_s)
        .num("ours_points_per_s", n / ours_s)
        .num("ours_2threads_points_per_s", n / ours2_s)
        .num("peer_points_per_s", n / peer_s)
        .integer("ours_leaves", ours.leaves)
        .integer("peer_leaves", peer.leaves)
        .integer("ours_depth", ours.depth)
        .integer("peer_depth", peer.depth)
        .boolean("trees_match",
                 ours.leaves == peer.leaves && ours.depth == peer.depth && ours2 == ours)
        .boolean("same_as_pointer_tree", same_as_pointer)
        .print();
  }
  return 0;
}

/// `mesh2d`: the 2D mesher against CGAL's Delaunay_mesher_2 (bench_mesh2d.cpp).
int run_mesh2d(const Options& opt) { return run_mesh2d_bench(opt.quick, opt.repeats()); }
/// `mesh3d`: the 3D mesher against TetGen (bench_mesh3d.cpp).
int run_mesh3d(const Options& opt) { return run_mesh3d_bench(opt.quick, opt.repeats(), opt.inputs); }
/// `features`: --boundary exact against CGAL Mesh_3 with protected features (bench_features.cpp).
int run_features(const Options& opt) { return run_features_bench(opt.quick, opt.inputs); }
/// `index`: our spatial indexes over triangles against CGAL's AABB_tree (bench_index.cpp).
int run_index(const Options& opt) { return run_index_bench(opt.quick, opt.repeats(), opt.inputs); }
/// `points3d`: 3D point sets as vertices, cavity vs warp vs TetGen (bench_points3d.cpp).
int run_points3d(const Options& opt) { return run_points3d_bench(opt.quick, opt.repeats(), opt.inputs); }

int run_whole(const Options& opt) {
  return run_whole_bench(opt.quick, opt.repeat.value_or(1), opt.inputs);  // long runs: 1
}

// ---- main ---------------------------------------------------------------------------------

struct Subcommand {
  std::string_view name;
  std::string_view summary;
  int (*run)(const Options&);
};

constexpr std::array kSubcommands{
    Subcommand{"tree", "build the octree (vs CGAL Orthtree refine)", run_tree},
    Subcommand{"linear", "build the linear octree, 1 and 2 threads (vs CGAL Orthtree refine)",
               run_linear},
    Subcommand{"balance", "2:1 face balance (vs CGAL Orthtree grade)", run_balance},
    Subcommand{"mesh2d", "2D mesher (vs CGAL Delaunay_mesher_2)", run_mesh2d},
    Subcommand{"mesh3d", "3D mesher on surfaces given as arguments (vs TetGen)", run_mesh3d},
    Subcommand{"index", "triangle indexes on surfaces given as arguments (vs CGAL AABB_tree)",
               run_index},
    Subcommand{"points3d", "3D point sets as mesh vertices: cavity vs warp vs TetGen",
               run_points3d},
    Subcommand{"whole", "the whole `treemesh mesh` command vs the `tetgen` command (children)",
               run_whole},
    Subcommand{"features", "--boundary exact on CAD surfaces (vs CGAL Mesh_3, protected features)",
               run_features},
};

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: treemesh-bench <subcommand> [--quick] [--n N] [--capacity K]\n"
               "                      [--dist uniform|clustered] [--repeat R] [INPUT...]\n"
               "Prints one JSON object per case on stdout.\nsubcommands:\n");
  for (const auto& s : kSubcommands)
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(s.name.size()), s.name.data(),
                 static_cast<int>(s.summary.size()), s.summary.data());
}

}  // namespace

int main(int argc, char** argv) {
  // Both peers run in this process with the same allocator. glibc serves blocks above 32 MiB
  // with mmap and unmaps them on free, so each repeat of ours (big arrays) would pay first-touch
  // page faults again while CGAL (many small node allocations) reuses its heap. Keep freed
  // memory in the heap for both, so that the repeats measure the algorithms, not the kernel.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
  const std::span<char* const> args(argv, static_cast<std::size_t>(argc));
  if (args.size() >= 2 && (std::string_view(args[1]) == "--help" ||
                           std::string_view(args[1]) == "-h")) {
    print_usage(stdout);
    return 0;
  }
  try {
    if (args.size() < 2) throw UsageError("missing subcommand");
    const std::string_view name = args[1];
    for (const auto& s : kSubcommands)
      if (s.name == name) return s.run(parse_options(args.subspan(2)));
    throw UsageError("unknown subcommand '" + std::string(name) + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "treemesh-bench: %s\n", e.what());
    print_usage(stderr);
    return 2;
  } catch (const std::exception& e) {  // treemesh::Error, std::bad_alloc, CGAL exceptions
    std::fprintf(stderr, "treemesh-bench: error: %s\n", e.what());
    return 1;
  }
}
