// 2:1 balance of the linear tree: the same leaves (levels, cells, point sets) as the pointer
// tree's balance on the same input (the oracle), for every kind, on uniform, clustered and
// adversarial inputs and every depth limit; the linear validator against the pointer one, and
// failing on unbalanced trees; idempotence; errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "support/point_sets.h"
#include "treemesh/core/error.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/linear_balance.h"
#include "treemesh/tree/linear_octree.h"
#include "treemesh/tree/linear_validate.h"
#include "treemesh/tree/orthtree.h"
#include "treemesh/tree/validate.h"

namespace treemesh::tree {
namespace {

using testing::clustered_points;
using testing::uniform_points;

template <class T>
class LinearBalanceTest : public ::testing::Test {};
template <int D>
struct DimT {
  static constexpr int value = D;
};
using Dims = ::testing::Types<DimT<2>, DimT<3>>;
TYPED_TEST_SUITE(LinearBalanceTest, Dims);

constexpr BalanceKind kKinds[] = {BalanceKind::face, BalanceKind::face_edge, BalanceKind::corner};

/// One deep cluster next to big empty cells: two points `gap` apart just above the plane x = 1/2
/// (so the leaves around them are as deep as the depth limit allows while the cells across the
/// plane stay empty), one near the low corner, and the corners of the unit cube.
template <int Dim>
std::vector<Vec<Dim>> deep_point_next_to_empty(double gap) {
  Vec<Dim> lo{}, hi, a, b, c;
  for (int i = 0; i < Dim; ++i) {
    hi[i] = 1;
    a[i] = b[i] = 0.3;
    c[i] = 1e-9;
  }
  a[0] = 0.5 + gap;
  b[0] = 0.5 + 2 * gap;
  return {lo, hi, a, b, c};
}

template <int Dim>
std::string describe(BalanceKind kind, std::uint32_t k, int depth) {
  return std::string(to_string(kind)) + " k=" + std::to_string(k) +
         " depth=" + std::to_string(depth) + " dim=" + std::to_string(Dim);
}

/// Builds both trees with the same parameters, balances both, and compares.
template <int Dim>
void expect_same_as_pointer_balance(const std::vector<Vec<Dim>>& p, std::uint32_t k, int depth,
                                    BalanceKind kind) {
  SCOPED_TRACE(describe<Dim>(kind, k, depth) + " n=" + std::to_string(p.size()));
  LinearOrthtreeParams lp;
  lp.capacity = k;
  lp.max_depth = depth;
  const auto lin = LinearOrthtree<Dim>::build(p, lp);
  OrthtreeParams op;
  op.capacity = k;
  op.max_depth = lin.max_depth();
  auto ptr = Orthtree<Dim>::build(p, op);
  BalanceParams bp;
  bp.kind = kind;
  balance(ptr, bp);
  const auto bal = balance<Dim>(lin, p, {kind});
  const Validation same = same_leaves(bal, ptr);
  EXPECT_TRUE(same) << same.message;
  const Validation ok = is_balanced(bal, kind);
  EXPECT_TRUE(ok) << ok.message;
  EXPECT_EQ(bal.leaf_count(), ptr.leaf_count());
  EXPECT_EQ(bal.size(), p.size());
  EXPECT_EQ(bal.capacity(), lin.capacity());
  EXPECT_EQ(bal.max_depth(), lin.max_depth());
}

TYPED_TEST(LinearBalanceTest, leaves_equal_the_pointer_balance_on_uniform_points) {
  constexpr int D = TypeParam::value;
  for (unsigned seed = 1; seed <= 2; ++seed)
    for (std::size_t n : {1u, 2u, 9u, 300u, 6000u})
      for (std::uint32_t k : {1u, 4u})
        for (BalanceKind kind : kKinds)
          expect_same_as_pointer_balance<D>(uniform_points<D>(n, seed * 17 + n), k, -1, kind);
}

TYPED_TEST(LinearBalanceTest, leaves_equal_the_pointer_balance_on_clustered_points) {
  constexpr int D = TypeParam::value;
  for (double sigma : {1e-2, 1e-4, 1e-7})
    for (std::uint32_t k : {1u, 5u})
      for (BalanceKind kind : kKinds)
        expect_same_as_pointer_balance<D>(clustered_points<D>(4000, 3, sigma, 5), k, -1, kind);
}

TYPED_TEST(LinearBalanceTest, leaves_equal_the_pointer_balance_at_every_depth_limit) {
  constexpr int D = TypeParam::value;
  const auto uniform = uniform_points<D>(2000, 3);
  const auto clustered = clustered_points<D>(2000, 2, 1e-5, 4);
  for (int depth = 0; depth <= LinearOrthtree<D>::kMaxKeyLevels; ++depth)
    for (BalanceKind kind : kKinds) {
      expect_same_as_pointer_balance<D>(uniform, 1, depth, kind);
      expect_same_as_pointer_balance<D>(clustered, 3, depth, kind);
    }
}

TYPED_TEST(LinearBalanceTest, a_deep_point_next_to_a_big_empty_cell_ripples_like_the_pointer_tree) {
  constexpr int D = TypeParam::value;
  for (double gap : {1e-3, 1e-6, 1e-9})
    for (int depth = 0; depth <= LinearOrthtree<D>::kMaxKeyLevels; ++depth)
      for (BalanceKind kind : kKinds)
        expect_same_as_pointer_balance<D>(deep_point_next_to_empty<D>(gap), 1, depth, kind);
}

TYPED_TEST(LinearBalanceTest, the_deep_point_tree_is_unbalanced_before_and_balanced_after) {
  constexpr int D = TypeParam::value;
  const auto p = deep_point_next_to_empty<D>(1e-6);
  const auto lin = LinearOrthtree<D>::build(p, {});
  const auto ptr = Orthtree<D>::build(p, {.max_depth = lin.max_depth()});
  for (BalanceKind kind : kKinds) {
    SCOPED_TRACE(to_string(kind));
    // The validator fails on the unbalanced tree, as the pointer tree's does on its twin.
    EXPECT_FALSE(is_balanced(lin, kind));
    EXPECT_FALSE(is_balanced(ptr, kind));
    const auto bal = balance<D>(lin, p, {kind});
    EXPECT_TRUE(is_balanced(bal, kind)) << is_balanced(bal, kind).message;
    EXPECT_GT(bal.leaf_count(), lin.leaf_count());
  }
  // Face balance does not imply corner balance here: the weaker tree fails the stronger check.
  const auto face = balance<D>(lin, p, {BalanceKind::face});
  EXPECT_FALSE(is_balanced(face, BalanceKind::corner));
}

TYPED_TEST(LinearBalanceTest, the_validator_agrees_with_the_pointer_trees_on_unbalanced_trees) {
  constexpr int D = TypeParam::value;
  std::vector<std::vector<Vec<D>>> inputs{uniform_points<D>(500, 8),
                                          clustered_points<D>(800, 2, 1e-4, 9),
                                          deep_point_next_to_empty<D>(1e-4)};
  std::size_t unbalanced = 0;
  for (const auto& p : inputs)
    for (std::uint32_t k : {1u, 3u}) {
      LinearOrthtreeParams lp;
      lp.capacity = k;
      const auto lin = LinearOrthtree<D>::build(p, lp);
      const auto ptr = Orthtree<D>::build(p, {.capacity = k, .max_depth = lin.max_depth()});
      for (BalanceKind kind : kKinds) {
        const bool ours = static_cast<bool>(is_balanced(lin, kind));
        EXPECT_EQ(ours, static_cast<bool>(is_balanced(ptr, kind))) << to_string(kind);
        unbalanced += !ours;
      }
    }
  EXPECT_GT(unbalanced, 0u);  // the check is exercised on both verdicts
}

TYPED_TEST(LinearBalanceTest, balancing_twice_changes_nothing) {
  constexpr int D = TypeParam::value;
  const auto p = clustered_points<D>(3000, 3, 1e-5, 12);
  const auto lin = LinearOrthtree<D>::build(p, {});
  for (BalanceKind kind : kKinds) {
    const auto once = balance<D>(lin, p, {kind});
    const auto twice = balance<D>(once, p, {kind});
    ASSERT_EQ(once.leaf_count(), twice.leaf_count());
    for (std::size_t i = 0; i < once.leaf_count(); ++i) {
      ASSERT_EQ(once.leaf_key(i), twice.leaf_key(i));
      ASSERT_EQ(once.leaf_level(i), twice.leaf_level(i));
      ASSERT_EQ(once.leaf_first(i), twice.leaf_first(i));
    }
    EXPECT_TRUE(std::equal(once.points_in_order().begin(), once.points_in_order().end(),
                           twice.points_in_order().begin()));
  }
}

TYPED_TEST(LinearBalanceTest, other_points_than_the_trees_are_refused) {
  constexpr int D = TypeParam::value;
  const auto p = deep_point_next_to_empty<D>(1e-3);
  const auto lin = LinearOrthtree<D>::build(p, {});
  const std::vector<Vec<D>> fewer(p.begin(), p.end() - 1);
  EXPECT_THROW(balance<D>(lin, fewer, {}), InputError);
  // Other points of the same count: the points of a leaf that balance splits are not in it.
  const auto u = uniform_points<D>(2000, 6);
  const auto ulin = LinearOrthtree<D>::build(u, {});
  auto rotated = u;
  std::rotate(rotated.begin(), rotated.begin() + 1, rotated.end());
  EXPECT_THROW(balance<D>(ulin, rotated, {}), InputError);
}

}  // namespace
}  // namespace treemesh::tree
