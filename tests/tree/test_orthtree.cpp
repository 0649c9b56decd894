// Construction of the point quadtree/octree: tie rule, boundaries, depth bound, invariants.
#include <gtest/gtest.h>

#include <cmath>

#include "support/point_sets.h"
#include "treemesh/core/error.h"
#include "treemesh/tree/orthtree.h"
#include "treemesh/tree/validate.h"

namespace treemesh::tree {

struct OrthtreeTestAccess {
  template <int D>
  static void move_point(Orthtree<D>& t, PointId i, const typename Orthtree<D>::Point& p) { t.points_[i] = p; }
  template <int D>
  static void set_capacity(Orthtree<D>& t, unsigned k) { t.params_.capacity = k; }
  template <int D>
  static void shift_child(Orthtree<D>& t) { t.nodes_[t.child(0, 1)].coord[0] += 2; }
};

namespace {

using testing::clustered_points;
using testing::grid_points;
using testing::min_distance;
using testing::uniform_points;

template <class T>
class OrthtreeTest : public ::testing::Test {};
template <int D>
struct DimT {
  static constexpr int value = D;
};
using Dims = ::testing::Types<DimT<2>, DimT<3>>;
TYPED_TEST_SUITE(OrthtreeTest, Dims);

template <int Dim>
Vec<Dim> filled(double v) {
  Vec<Dim> p;
  p.fill(v);
  return p;
}

TYPED_TEST(OrthtreeTest, tie_rule_sends_points_on_split_planes_to_the_low_side) {
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  // Root [0,1]^D; the middle point lies on every split plane of the root.
  std::vector<Vec<D>> pts{filled<D>(0.5), filled<D>(0.75), filled<D>(0.25)};
  auto t = T::build(pts, filled<D>(0.0), 1.0, {.capacity = 1});
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
  const NodeId mid_leaf = t.leaf_of(0);
  // The point on the planes is in the all-low child (slot 0) of the root and at its far corner.
  NodeId n = mid_leaf;
  while (t.node(n).parent != t.root()) n = t.node(n).parent;
  EXPECT_EQ(t.node(n).slot, 0);
  const auto b = t.cell(mid_leaf);
  for (int a = 0; a < D; ++a) EXPECT_EQ(b.hi[a], 0.5);
  // 0.75 goes high on every axis and 0.25 low; both planes are exact.
  EXPECT_EQ(t.child_slot(t.root(), filled<D>(0.75)), T::kChildren - 1);
  EXPECT_EQ(t.child_slot(t.root(), filled<D>(0.5)), 0);
  EXPECT_EQ(t.child_slot(t.root(), filled<D>(std::nextafter(0.5, 1.0))), T::kChildren - 1);
}

TYPED_TEST(OrthtreeTest, points_on_the_root_boundary_are_inside) {
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  std::vector<Vec<D>> pts{filled<D>(0.0), filled<D>(1.0), filled<D>(0.999), filled<D>(1e-300)};
  auto t = T::build(pts, filled<D>(0.0), 1.0, {.capacity = 1, .max_depth = 40});
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
  EXPECT_EQ(t.locate(filled<D>(1.0)), t.leaf_of(1));
  EXPECT_EQ(t.locate(filled<D>(0.0)), t.leaf_of(0));
  EXPECT_EQ(t.locate(filled<D>(1.0 + 1e-12)), kNoNode);
  EXPECT_EQ(t.locate(filled<D>(-1e-300)), kNoNode);
  // The far-corner point is in the leaf touching the far corner.
  const auto b = t.cell(t.leaf_of(1));
  for (int a = 0; a < D; ++a) EXPECT_EQ(b.hi[a], 1.0);
}

TYPED_TEST(OrthtreeTest, exact_planes_where_subtraction_rounds) {
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  // Points a hair above and below planes far from the origin: x - lo rounds onto the plane,
  // the exact correction must still put them on the right side.
  std::vector<Vec<D>> pts;
  const double plane = -0.5;
  for (int i = 0; i < 50; ++i) {
    pts.push_back(filled<D>(std::nextafter(plane, 1.0)));
    pts.push_back(filled<D>(std::nextafter(plane, -1.0)));
    pts.push_back(filled<D>(-std::ldexp(1.0, -60 + i)));
  }
  auto t = T::build(pts, filled<D>(-1.0), 1.0, {.capacity = 1, .max_depth = 52});
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
}

TYPED_TEST(OrthtreeTest, root_is_an_aligned_power_of_two_cube_containing_the_points) {
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  auto pts = uniform_points<D>(500, 7, -3.7, 12.2);
  auto t = T::build(pts);
  int e;
  EXPECT_EQ(std::frexp(t.side(), &e), 0.5);
  EXPECT_LE(t.side(), 4 * (12.2 + 3.7));
  for (int a = 0; a < D; ++a) EXPECT_EQ(std::fmod(t.origin()[a], t.side() / 256), 0.0);
  for (const auto& p : pts) EXPECT_TRUE(t.cell(t.root()).contains(p));
  EXPECT_TRUE(is_valid(t)) << is_valid(t).message;
}

// Lecture / de Berg Lemma 14.1: depth <= log2(s/c) + 3/2 in 2D. In Dim dimensions a cell of
// depth i has diameter sqrt(Dim) s / 2^i, so internal nodes satisfy i <= log2(s/c) + log2(sqrt(Dim))
// and the depth bound is log2(s/c) + log2(sqrt(Dim)) + 1 (3D: log2(s/c) + 1.79).
template <int D>
void expect_depth_bound(const std::vector<Vec<D>>& pts, unsigned k) {
  auto t = Orthtree<D>::build(pts, {.capacity = k, .max_depth = 52});
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
  const double c = min_distance<D>(pts);
  const double bound = std::log2(t.side() / c) + 0.5 * std::log2(double(D)) + 1.0;
  EXPECT_LT(t.depth(), 52) << "the depth cap must not be what limits the tree";
  EXPECT_LE(t.depth(), bound) << "c = " << c << ", s = " << t.side();
}

TYPED_TEST(OrthtreeTest, depth_bound_holds_on_uniform_points) {
  constexpr int D = TypeParam::value;
  for (unsigned seed = 1; seed <= 5; ++seed) expect_depth_bound<D>(uniform_points<D>(1500, seed), 1);
}

TYPED_TEST(OrthtreeTest, depth_bound_holds_on_clustered_points_down_to_1e9_spread) {
  constexpr int D = TypeParam::value;
  for (double sigma : {1e-2, 1e-4, 1e-6, 1e-9}) {
    SCOPED_TRACE(sigma);
    expect_depth_bound<D>(clustered_points<D>(1200, 5, sigma, 11), 1);
    expect_depth_bound<D>(clustered_points<D>(1200, 3, sigma, 12), 4);
  }
}

TYPED_TEST(OrthtreeTest, depth_bound_holds_on_grids) {
  constexpr int D = TypeParam::value;
  expect_depth_bound<D>(grid_points<D>(D == 2 ? 33 : 11, 0.1, 0.05), 1);
  expect_depth_bound<D>(grid_points<D>(D == 2 ? 20 : 8, 1.0 / 3.0), 1);
}

TYPED_TEST(OrthtreeTest, bucket_capacity_and_max_depth_are_respected) {
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  auto pts = clustered_points<D>(4000, 4, 1e-3, 3);
  for (unsigned k : {1u, 3u, 10u, 64u}) {
    for (int md : {0, 2, 6, 32}) {
      auto t = T::build(pts, {.capacity = k, .max_depth = md});
      ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
      EXPECT_LE(t.depth(), md);
      // A leaf is split only when it overflows: every internal node holds more than k points.
      std::vector<NodeId> stack{t.root()};
      while (!stack.empty()) {
        NodeId n = stack.back();
        stack.pop_back();
        if (t.is_leaf(n)) continue;
        EXPECT_GT(t.node(n).count, k);
        for (int s = 0; s < T::kChildren; ++s) stack.push_back(t.child(n, s));
      }
      EXPECT_EQ(t.size(), pts.size());
    }
  }
}

TYPED_TEST(OrthtreeTest, duplicate_points_stop_at_max_depth) {
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  std::vector<Vec<D>> pts(5, filled<D>(0.3));
  pts.push_back(filled<D>(0.9));
  auto t = T::build(pts, {.capacity = 2, .max_depth = 12});
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
  EXPECT_EQ(t.depth(), 12);
  EXPECT_EQ(t.node(t.leaf_of(0)).count, 5u);
}

TYPED_TEST(OrthtreeTest, large_build_matches_a_one_level_at_a_time_insertion) {
  // The multi-level radix construction must give exactly the tree of repeated insertion.
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  auto pts = clustered_points<D>(20000, 6, 2e-3, 5);
  auto a = T::build(pts, {.capacity = 3});
  ASSERT_TRUE(is_valid(a)) << is_valid(a).message;
  auto b = T::build(std::vector<Vec<D>>{}, a.origin(), a.side(), {.capacity = 3});
  for (const auto& p : pts) b.insert(p);
  ASSERT_TRUE(is_valid(b)) << is_valid(b).message;
  EXPECT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.depth(), b.depth());
  for (PointId i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(a.cell(a.leaf_of(i)).lo, b.cell(b.leaf_of(i)).lo);
    ASSERT_EQ(a.node(a.leaf_of(i)).level, b.node(b.leaf_of(i)).level);
  }
}

TYPED_TEST(OrthtreeTest, is_valid_detects_corrupted_trees) {
  // The validator must be able to fail.
  constexpr int D = TypeParam::value;
  using T = Orthtree<D>;
  auto t = T::build(uniform_points<D>(100, 3), {.capacity = 1});
  ASSERT_TRUE(is_valid(t));
  {
    auto u = t;  // a point moved out of its leaf's cell
    OrthtreeTestAccess::move_point(u, 0, filled<D>(0.999999));
    if (u.locate(u.point(0)) != u.leaf_of(0)) {
      EXPECT_FALSE(is_valid(u));
      EXPECT_NE(is_valid(u).message.find("not in the cell"), std::string::npos) << is_valid(u).message;
    }
  }
  {
    auto u = t;  // an overfull leaf above max_depth
    OrthtreeTestAccess::set_capacity(u, 0);
    EXPECT_FALSE(is_valid(u));
  }
  {
    auto u = t;  // a child with the wrong coordinates
    OrthtreeTestAccess::shift_child(u);
    EXPECT_FALSE(is_valid(u));
    EXPECT_NE(is_valid(u).message.find("quadrant/octant"), std::string::npos) << is_valid(u).message;
  }
  T empty;
  EXPECT_FALSE(is_valid(empty));
  EXPECT_NE(is_valid(empty).message.find("no root"), std::string::npos);
}

}  // namespace
}  // namespace treemesh::tree
