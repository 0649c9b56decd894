// The linear quadtree/octree: the same leaves as the lecture's pointer tree (the oracle), the
// leaf invariants, Morton order, locate against brute force, threads, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "support/point_sets.h"
#include "treemesh/core/error.h"
#include "treemesh/tree/linear_octree.h"
#include "treemesh/tree/linear_validate.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

struct LinearOrthtreeTestAccess {
  template <int D>
  static void swap_points(LinearOrthtree<D>& t, std::size_t a, std::size_t b) {
    std::swap(t.order_[a], t.order_[b]);
  }
  template <int D>
  static void set_level(LinearOrthtree<D>& t, std::size_t i, int level) {
    t.level_[i] = static_cast<std::uint8_t>(level);
  }
  template <int D>
  static void set_capacity(LinearOrthtree<D>& t, unsigned k) {
    t.capacity_ = k;
  }
};

namespace {

using testing::clustered_points;
using testing::uniform_points;

template <class T>
class LinearOrthtreeTest : public ::testing::Test {};
template <int D>
struct DimT {
  static constexpr int value = D;
};
using Dims = ::testing::Types<DimT<2>, DimT<3>>;
TYPED_TEST_SUITE(LinearOrthtreeTest, Dims);

/// Points with many exact duplicates and coordinates on split planes: values j / 16 and a few
/// random ones, each repeated.
template <int Dim>
std::vector<Vec<Dim>> duplicate_heavy(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> grid(0, 16);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec<Dim>> distinct;
  for (int i = 0; i < 40; ++i) {
    Vec<Dim> p;
    for (auto& x : p) x = i % 2 ? grid(rng) / 16.0 : u(rng);
    distinct.push_back(p);
  }
  std::vector<Vec<Dim>> out;
  while (out.size() < n) out.push_back(distinct[rng() % distinct.size()]);
  return out;
}

/// The pointer tree with the linear tree's parameters.
template <int Dim>
Orthtree<Dim> pointer_tree(const std::vector<Vec<Dim>>& p, const LinearOrthtree<Dim>& lin) {
  OrthtreeParams op;
  op.capacity = lin.capacity();
  op.max_depth = lin.max_depth();
  return Orthtree<Dim>::build(p, op);
}

template <int Dim>
void expect_same_as_pointer_tree(const std::vector<Vec<Dim>>& p, std::uint32_t k, int depth) {
  LinearOrthtreeParams lp;
  lp.capacity = k;
  lp.max_depth = depth;
  const auto lin = LinearOrthtree<Dim>::build(p, lp);
  const auto ptr = pointer_tree<Dim>(p, lin);
  const Validation valid = is_valid<Dim>(lin, p);
  EXPECT_TRUE(valid) << valid.message;
  const Validation same = same_leaves(lin, ptr);
  EXPECT_TRUE(same) << "n=" << p.size() << " k=" << k << " depth=" << depth << ": " << same.message;
  EXPECT_EQ(lin.leaf_count(), ptr.leaf_count());
  EXPECT_EQ(lin.depth(), ptr.depth());
}

TYPED_TEST(LinearOrthtreeTest, leaves_equal_the_pointer_trees_on_uniform_points) {
  constexpr int D = TypeParam::value;
  for (unsigned seed = 1; seed <= 4; ++seed)
    for (std::size_t n : {1u, 2u, 7u, 100u, 5000u, 70000u})
      for (std::uint32_t k : {1u, 3u, 10u})
        expect_same_as_pointer_tree<D>(uniform_points<D>(n, seed * 31 + n), k, -1);
}

TYPED_TEST(LinearOrthtreeTest, leaves_equal_the_pointer_trees_on_clustered_points) {
  constexpr int D = TypeParam::value;
  for (double sigma : {1e-2, 1e-4, 1e-6})
    for (std::uint32_t k : {1u, 4u, 10u})
      expect_same_as_pointer_tree<D>(clustered_points<D>(20000, 5, sigma, 7), k, -1);
}

TYPED_TEST(LinearOrthtreeTest, leaves_equal_the_pointer_trees_with_duplicates_and_plane_points) {
  constexpr int D = TypeParam::value;
  for (unsigned seed = 1; seed <= 3; ++seed)
    for (std::uint32_t k : {1u, 2u, 5u, 50u})
      for (int depth : {0, 1, 3, 8, -1})
        expect_same_as_pointer_tree<D>(duplicate_heavy<D>(3000, seed), k, depth);
}

TYPED_TEST(LinearOrthtreeTest, leaves_equal_the_pointer_trees_at_every_depth_limit) {
  constexpr int D = TypeParam::value;
  // Clustered points reach every limit with many points per cell, so the radix passes near
  // the limit are wide (a 2D pass of 4 or 5 levels once sorted 6 and went below max_depth).
  for (double sigma : {1e-3, 1e-5, 1e-7})
    for (int depth = 0; depth <= LinearOrthtree<D>::kMaxKeyLevels; ++depth)
      for (std::uint32_t k : {1u, 10u})
        expect_same_as_pointer_tree<D>(clustered_points<D>(2000, 2, sigma, 4), k, depth);
}

TYPED_TEST(LinearOrthtreeTest, leaves_equal_the_pointer_trees_for_shifted_and_large_roots) {
  constexpr int D = TypeParam::value;
  // A box straddling 0 (origin on a finer grid) and one far from the origin (few exact levels).
  for (double lo : {-0.3, 1e6, -1e12}) {
    auto p = uniform_points<D>(20000, 5, lo, lo + 0.7);
    expect_same_as_pointer_tree<D>(p, 1, -1);
    expect_same_as_pointer_tree<D>(p, 8, -1);
  }
}

TYPED_TEST(LinearOrthtreeTest, every_point_is_in_exactly_one_leaf_that_holds_it) {
  constexpr int D = TypeParam::value;
  const auto p = uniform_points<D>(30000, 3);
  const auto t = LinearOrthtree<D>::build(p, {});
  std::vector<int> times(p.size(), 0);
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    const auto c = t.cell(i);
    for (auto id : t.leaf_points(i)) {
      ++times[id];
      for (int a = 0; a < D; ++a) {
        EXPECT_LE(c.lo[a], p[id][a]);
        EXPECT_LE(p[id][a], c.hi[a]);
      }
    }
    EXPECT_LE(t.leaf_size(i), 1u);
    EXPECT_TRUE(std::is_sorted(t.leaf_points(i).begin(), t.leaf_points(i).end()));
  }
  EXPECT_TRUE(std::all_of(times.begin(), times.end(), [](int x) { return x == 1; }));
}

TYPED_TEST(LinearOrthtreeTest, only_leaves_at_the_depth_limit_exceed_the_capacity) {
  constexpr int D = TypeParam::value;
  const auto p = duplicate_heavy<D>(5000, 9);
  LinearOrthtreeParams lp;
  lp.capacity = 3;
  lp.max_depth = 12;
  const auto t = LinearOrthtree<D>::build(p, lp);
  std::size_t over = 0;
  for (std::size_t i = 0; i < t.leaf_count(); ++i)
    if (t.leaf_size(i) > 3) {
      EXPECT_EQ(t.leaf_level(i), 12);
      ++over;
    }
  EXPECT_GT(over, 0u);  // 40 distinct points, each repeated about 125 times
}

TYPED_TEST(LinearOrthtreeTest, leaves_are_in_strictly_increasing_morton_order) {
  constexpr int D = TypeParam::value;
  const auto p = clustered_points<D>(20000, 4, 1e-3, 11);
  LinearOrthtreeParams lp;
  lp.capacity = 2;
  const auto t = LinearOrthtree<D>::build(p, lp);
  // Morton order from the integer cells: interleave the coordinates at the key level.
  auto morton = [&](std::size_t i) {
    const auto c = t.leaf_coord(i);
    const int s = t.key_level() - t.leaf_level(i);
    std::uint64_t k = 0;
    for (int b = 0; b < t.key_level(); ++b)
      for (int a = 0; a < D; ++a) k |= (((c[a] << s) >> b) & 1) << (D * b + a);
    return k;
  };
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    EXPECT_EQ(morton(i), t.leaf_key(i));
    if (i > 0) {
      EXPECT_LT(t.leaf_key(i - 1), t.leaf_key(i));
    }
  }
}

TYPED_TEST(LinearOrthtreeTest, locate_equals_brute_force_and_the_pointer_tree) {
  constexpr int D = TypeParam::value;
  for (std::uint32_t k : {1u, 6u}) {
    auto p = duplicate_heavy<D>(300, 4);
    const auto extra = uniform_points<D>(300, 5);
    p.insert(p.end(), extra.begin(), extra.end());
    LinearOrthtreeParams lp;
    lp.capacity = k;
    const auto t = LinearOrthtree<D>::build(p, lp);
    const auto ptr = pointer_tree<D>(p, t);
    std::vector<NodeId> ptr_leaves;
    ptr.for_each_leaf([&](NodeId n) { ptr_leaves.push_back(n); });
    ASSERT_EQ(ptr_leaves.size(), t.leaf_count());
    // Queries: the points, fresh random points, points on the planes j / 32, outside points.
    auto queries = uniform_points<D>(300, 6, -0.05, 1.05);
    queries.insert(queries.end(), p.begin(), p.end());
    std::mt19937_64 rng(8);
    for (int i = 0; i < 200; ++i) {
      Vec<D> q;
      for (auto& x : q) x = static_cast<double>(rng() % 33) / 32.0;
      queries.push_back(q);
    }
    for (const auto& q : queries) {
      std::size_t brute = LinearOrthtree<D>::kNoLeaf;
      for (std::size_t i = 0; i < t.leaf_count(); ++i) {
        const auto c = t.cell(i);
        const auto cc = t.leaf_coord(i);
        bool in = true;
        for (int a = 0; a < D; ++a)
          in = in && (cc[a] == 0 ? q[a] >= c.lo[a] : q[a] > c.lo[a]) && q[a] <= c.hi[a];
        if (in) {
          EXPECT_EQ(brute, LinearOrthtree<D>::kNoLeaf) << "two leaves hold a point";
          brute = i;
        }
      }
      const std::size_t got = t.locate(q);
      EXPECT_EQ(got, brute);
      const NodeId pn = ptr.locate(q);
      if (got == LinearOrthtree<D>::kNoLeaf)
        EXPECT_EQ(pn, kNoNode);
      else
        EXPECT_EQ(pn, ptr_leaves[got]);
    }
  }
}

TYPED_TEST(LinearOrthtreeTest, the_result_does_not_depend_on_the_thread_count) {
  constexpr int D = TypeParam::value;
  for (const auto& p : {uniform_points<D>(300000, 2), clustered_points<D>(200000, 3, 1e-4, 2)}) {
    LinearOrthtreeParams lp;
    lp.capacity = 2;
    const auto a = LinearOrthtree<D>::build(p, lp);
    lp.threads = 2;
    const auto b = LinearOrthtree<D>::build(p, lp);
    ASSERT_EQ(a.leaf_count(), b.leaf_count());
    for (std::size_t i = 0; i < a.leaf_count(); ++i) {
      ASSERT_EQ(a.leaf_key(i), b.leaf_key(i));
      ASSERT_EQ(a.leaf_level(i), b.leaf_level(i));
      ASSERT_EQ(a.leaf_first(i), b.leaf_first(i));
    }
    EXPECT_TRUE(std::equal(a.points_in_order().begin(), a.points_in_order().end(),
                           b.points_in_order().begin()));
    const Validation v = same_leaves(b, pointer_tree<D>(p, b));
    EXPECT_TRUE(v) << v.message;
  }
}

TYPED_TEST(LinearOrthtreeTest, a_single_point_is_one_root_leaf) {
  constexpr int D = TypeParam::value;
  std::vector<Vec<D>> p(1);
  p[0].fill(0.25);
  const auto t = LinearOrthtree<D>::build(p, {});
  ASSERT_EQ(t.leaf_count(), 1u);
  EXPECT_EQ(t.leaf_level(0), 0);
  EXPECT_EQ(t.locate(p[0]), 0u);
  const Validation v = same_leaves(t, pointer_tree<D>(p, t));
  EXPECT_TRUE(v) << v.message;
}

TYPED_TEST(LinearOrthtreeTest, the_validator_reports_corrupted_trees) {
  constexpr int D = TypeParam::value;
  const auto p = uniform_points<D>(2000, 12);
  const auto good = LinearOrthtree<D>::build(p, {});
  ASSERT_TRUE(is_valid<D>(good, p));
  {
    auto t = good;  // two points of different leaves exchanged
    LinearOrthtreeTestAccess::swap_points(t, 0, t.size() - 1);
    const Validation v = is_valid<D>(t, p);
    EXPECT_FALSE(v);
    EXPECT_NE(v.message.find("is not in the cell"), std::string::npos) << v.message;
    EXPECT_FALSE(same_leaves(t, pointer_tree<D>(p, good)));
  }
  {
    auto t = good;  // a leaf one level too deep: the tiling breaks
    LinearOrthtreeTestAccess::set_level(t, 1, t.leaf_level(1) + 1);
    const Validation v = is_valid<D>(t, p);
    EXPECT_FALSE(v);
    EXPECT_NE(v.message.find("Morton order"), std::string::npos) << v.message;
  }
  {
    auto t = good;  // capacity raised after the build: the parents should not have split
    LinearOrthtreeTestAccess::set_capacity(t, 1000);
    const Validation v = is_valid<D>(t, p);
    EXPECT_FALSE(v);
    EXPECT_NE(v.message.find("should not have split"), std::string::npos) << v.message;
  }
}

template <int D>
void expect_error_message(const std::vector<Vec<D>>& p, const LinearOrthtreeParams& lp,
                          const std::string& part) {
  try {
    (void)LinearOrthtree<D>::build(p, lp);
    ADD_FAILURE() << "no exception, expected one with '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TYPED_TEST(LinearOrthtreeTest, errors_name_the_problem) {
  constexpr int D = TypeParam::value;
  using T = LinearOrthtree<D>;
  const auto p = uniform_points<D>(10, 1);
  EXPECT_THROW(T::build(std::vector<Vec<D>>{}, {}), InputError);
  expect_error_message<D>({}, {}, "empty point set");
  auto bad = p;
  bad[3][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(T::build(bad, {}), InputError);
  expect_error_message<D>(bad, {}, "point 3 (0-based) has a non-finite coordinate");
  auto inf = uniform_points<D>(11, 2);  // the last point: past the pairs of the vector loop
  inf[10][D - 1] = std::numeric_limits<double>::infinity();
  expect_error_message<D>(inf, {}, "point 10 (0-based) has a non-finite coordinate");
  std::vector<Vec<D>> same(4, p[0]);
  expect_error_message<D>(same, {}, "all 4 points are identical");
  LinearOrthtreeParams lp;
  lp.capacity = 0;
  EXPECT_THROW(T::build(p, lp), ParameterError);
  expect_error_message<D>(p, lp, "capacity must be at least 1");
  lp = {};
  lp.max_depth = T::kMaxKeyLevels + 1;
  EXPECT_THROW(T::build(p, lp), ParameterError);
  expect_error_message<D>(p, lp, "exceeds the linear tree's key depth");
  lp.max_depth = 20;  // a root near 1e12 represents 13 levels
  expect_error_message<D>(uniform_points<D>(10, 1, 1e12, 1e12 + 1), lp,
                          "split planes below depth 13 are not exact doubles");
  lp.max_depth = -2;
  expect_error_message<D>(p, lp, "max_depth must be >= 0");
}

}  // namespace
}  // namespace treemesh::tree
