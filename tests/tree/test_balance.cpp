// 2:1 balance: properties after balance(kind), idempotence, node bound, validator checks.
#include <gtest/gtest.h>

#include "support/point_sets.h"
#include "support/tree_oracles.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/validate.h"

namespace treemesh::tree {
namespace {

template <class T>
class BalanceTest : public ::testing::Test {};
template <int D>
struct DimT {
  static constexpr int value = D;
};
using Dims = ::testing::Types<DimT<2>, DimT<3>>;
TYPED_TEST_SUITE(BalanceTest, Dims);

constexpr BalanceKind kKinds[] = {BalanceKind::face, BalanceKind::face_edge, BalanceKind::corner};

template <int D>
std::vector<std::vector<Vec<D>>> inputs(std::size_t n) {
  return {testing::uniform_points<D>(n, 1), testing::clustered_points<D>(n, 3, 1e-3, 2),
          testing::clustered_points<D>(n, 2, 1e-7, 3),
          testing::grid_points<D>(D == 2 ? 15 : 6, 0.037, 0.01)};
}

// Lecture: a split is charged to one of the surrounding old cells of the same size, at most
// 3^Dim - 1 per old node (8 in 2D, 26 in 3D).
template <int D>
constexpr std::size_t kSplitsPerNode = D == 2 ? 8 : 26;

TYPED_TEST(BalanceTest, balanced_valid_idempotent_and_within_the_node_bound) {
  constexpr int D = TypeParam::value;
  double worst_ratio = 0;
  for (const auto& pts : inputs<D>(D == 2 ? 3000 : 1500)) {
    for (unsigned k : {1u, 5u}) {
      for (BalanceKind kind : kKinds) {
        SCOPED_TRACE(std::string(to_string(kind)) + " k=" + std::to_string(k));
        auto t = Orthtree<D>::build(pts, {.capacity = k});
        const std::size_t m = t.node_count();
        const auto st = balance(t, {kind});
        EXPECT_TRUE(is_valid(t)) << is_valid(t).message;
        EXPECT_TRUE(is_balanced(t, kind)) << is_balanced(t, kind).message;
        EXPECT_EQ(st.nodes_after, t.node_count());
        EXPECT_EQ(st.nodes_after, m + st.splits * Orthtree<D>::kChildren);
        EXPECT_LE(st.splits, kSplitsPerNode<D> * m);
        worst_ratio = std::max(worst_ratio, double(st.splits) / double(m));
        const auto again = balance(t, {kind});
        EXPECT_EQ(again.splits, 0u);
        EXPECT_EQ(again.nodes_after, st.nodes_after);
        // Stronger kinds imply the weaker ones.
        if (kind != BalanceKind::face) {
          EXPECT_TRUE(is_balanced(t, BalanceKind::face));
        }
      }
    }
  }
  std::printf("[ info ] %dD worst splits per original node: %.3f (bound %zu)\n", D, worst_ratio,
              kSplitsPerNode<D>);
}

template <int D>
std::vector<std::pair<int, typename Orthtree<D>::Coord>> leaf_cells(const Orthtree<D>& t) {
  std::vector<std::pair<int, typename Orthtree<D>::Coord>> out;
  t.for_each_leaf([&](NodeId n) { out.emplace_back(t.node(n).level, t.node(n).coord); });
  return out;
}

TYPED_TEST(BalanceTest, ripple_and_the_lecture_worklist_give_the_same_tree) {
  constexpr int D = TypeParam::value;
  for (const auto& pts : inputs<D>(D == 2 ? 2000 : 1000)) {
    for (BalanceKind kind : kKinds) {
      auto a = Orthtree<D>::build(pts, {.capacity = 2});
      auto b = a;
      const auto sa = balance(a, {kind, BalanceAlgorithm::ripple});
      const auto sb = balance(b, {kind, BalanceAlgorithm::worklist});
      EXPECT_EQ(sa.splits, sb.splits);
      EXPECT_EQ(leaf_cells(a), leaf_cells(b));
      EXPECT_TRUE(is_balanced(b, kind)) << is_balanced(b, kind).message;
      EXPECT_TRUE(is_valid(b)) << is_valid(b).message;
    }
  }
}

TYPED_TEST(BalanceTest, validator_agrees_with_brute_force_over_leaf_pairs) {
  constexpr int D = TypeParam::value;
  std::size_t unbalanced_seen = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    auto pts = testing::clustered_points<D>(D == 2 ? 150 : 60, 2, 1e-4, seed);
    for (BalanceKind kind : kKinds) {
      auto t = Orthtree<D>::build(pts, {.capacity = 1});
      const bool before = is_balanced(t, kind).ok;
      EXPECT_EQ(before, testing::brute_is_balanced(t, kind));
      unbalanced_seen += !before;
      balance(t, {kind});
      EXPECT_TRUE(testing::brute_is_balanced(t, kind));
      EXPECT_TRUE(is_balanced(t, kind)) << is_balanced(t, kind).message;
      for (BalanceKind other : kKinds)
        EXPECT_EQ(is_balanced(t, other).ok, testing::brute_is_balanced(t, other));
    }
  }
  EXPECT_GT(unbalanced_seen, 0u) << "the inputs must exercise the unbalanced case";
}

TYPED_TEST(BalanceTest, balance_moves_points_into_children) {
  constexpr int D = TypeParam::value;
  auto pts = testing::clustered_points<D>(500, 2, 1e-5, 9);
  pts.push_back(Vec<D>{});  // a lone point in a big cell far from the clusters
  auto t = Orthtree<D>::build(pts, {.capacity = 4});
  balance(t, {BalanceKind::corner});
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
  for (PointId i = 0; i < pts.size(); ++i) EXPECT_EQ(t.locate(pts[i]), t.leaf_of(i));
}

TEST(BalanceTest2D, lecture_example_splits_the_big_neighbour) {
  // A deep cluster in the SW corner of the NE quadrant forces the large SE and NW quadrants to split.
  std::vector<Vec<2>> pts{{2.01, 2.01}, {2.02, 2.02}, {3.9, 3.9}};
  auto t = Quadtree::build(pts, {0.0, 0.0}, 4.0, {.capacity = 1});
  EXPECT_FALSE(is_balanced(t, BalanceKind::face));
  const auto st = balance(t, {BalanceKind::face});
  EXPECT_GT(st.splits, 0u);
  EXPECT_TRUE(is_balanced(t, BalanceKind::face));
  EXPECT_TRUE(testing::brute_is_balanced(t, BalanceKind::face));
  EXPECT_FALSE(t.is_leaf(t.child(t.root(), 1)));  // SE quadrant split
  EXPECT_FALSE(t.is_leaf(t.child(t.root(), 2)));  // NW quadrant split
}

TEST(BalanceTest2D, face_edge_equals_face_in_2d) {
  EXPECT_EQ(directions<2>(BalanceKind::face_edge).size(), directions<2>(BalanceKind::face).size());
  EXPECT_EQ(directions<3>(BalanceKind::face).size(), 6u);
  EXPECT_EQ(directions<3>(BalanceKind::face_edge).size(), 18u);
  EXPECT_EQ(directions<3>(BalanceKind::corner).size(), 26u);
}

}  // namespace
}  // namespace treemesh::tree
