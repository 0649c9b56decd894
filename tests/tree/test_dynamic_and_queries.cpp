// Insert/remove after construction, and the box and nearest-point queries, against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "support/point_sets.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/query.h"
#include "treemesh/tree/validate.h"

namespace treemesh::tree {
namespace {

template <class T>
class DynamicTest : public ::testing::Test {};
template <int D>
struct DimT {
  static constexpr int value = D;
};
using Dims = ::testing::Types<DimT<2>, DimT<3>>;
TYPED_TEST_SUITE(DynamicTest, Dims);

template <int D>
std::vector<PointId> brute_box(const Orthtree<D>& t, const Box<D>& b) {
  std::vector<PointId> out;
  for (PointId i = 0; i < t.point_id_count(); ++i)
    if (t.is_live(i) && b.contains(t.point(i))) out.push_back(i);
  return out;
}

template <int D>
PointId brute_nearest(const Orthtree<D>& t, const typename Orthtree<D>::Point& q) {
  PointId best = kNoPoint;
  double bd = 1e300;
  for (PointId i = 0; i < t.point_id_count(); ++i) {
    if (!t.is_live(i)) continue;
    const double d = squared_distance<D>(t.point(i), q);
    if (d < bd) bd = d, best = i;
  }
  return best;
}

template <int D>
void expect_queries_match(const Orthtree<D>& t, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  for (int r = 0; r < 20; ++r) {
    Box<D> b;
    for (int a = 0; a < D; ++a) {
      double x = u(rng), y = u(rng);
      b.lo[a] = std::min(x, y);
      b.hi[a] = std::max(x, y);
    }
    auto got = points_in_box(t, b);
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, brute_box(t, b));
    Vec<D> q;
    for (auto& c : q) c = u(rng);
    ASSERT_EQ(nearest_point(t, q), brute_nearest(t, q));
  }
}

TYPED_TEST(DynamicTest, random_inserts_and_removes_keep_the_tree_valid_and_queries_exact) {
  constexpr int D = TypeParam::value;
  std::mt19937_64 rng(42);
  for (unsigned k : {1u, 4u}) {
    auto t = Orthtree<D>::build(testing::uniform_points<D>(200, 5), Vec<D>{}, 1.0, {.capacity = k});
    std::vector<PointId> live(200);
    for (PointId i = 0; i < 200; ++i) live[i] = i;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1e-4);
    for (int step = 0; step < 600; ++step) {
      if (live.empty() || rng() % 3 != 0) {
        Vec<D> p;
        for (auto& c : p) c = u(rng);
        if (step % 5 == 0 && !live.empty()) {  // clustered inserts next to an existing point
          p = t.point(live[rng() % live.size()]);
          for (auto& c : p) c = std::clamp(c + g(rng), 0.0, 1.0);
        }
        live.push_back(t.insert(p));
      } else {
        const std::size_t j = rng() % live.size();
        t.remove(live[j]);
        live.erase(live.begin() + j);
      }
      ASSERT_TRUE(is_valid(t)) << "step " << step << ": " << is_valid(t).message;
      ASSERT_EQ(t.size(), live.size());
      if (step % 50 == 0) expect_queries_match(t, rng);
    }
    expect_queries_match(t, rng);
  }
}

TYPED_TEST(DynamicTest, removing_all_but_k_points_merges_back_to_a_single_leaf) {
  constexpr int D = TypeParam::value;
  auto pts = testing::clustered_points<D>(300, 3, 1e-3, 8);
  auto t = Orthtree<D>::build(pts, {.capacity = 3});
  const std::size_t nodes = t.node_count();
  ASSERT_GT(nodes, 1u);
  for (PointId i = 3; i < pts.size(); ++i) t.remove(i);
  ASSERT_TRUE(is_valid(t)) << is_valid(t).message;
  EXPECT_EQ(t.node_count(), 1u);
  EXPECT_TRUE(t.is_leaf(t.root()));
  // Re-inserting the same points rebuilds the same tree in the freed child blocks.
  const std::size_t storage = t.node_capacity();
  for (PointId i = 3; i < pts.size(); ++i) t.insert(pts[i]);
  EXPECT_TRUE(is_valid(t)) << is_valid(t).message;
  EXPECT_EQ(t.node_count(), nodes);
  EXPECT_EQ(t.node_capacity(), storage);
}

TYPED_TEST(DynamicTest, queries_on_a_balanced_clustered_tree_match_brute_force) {
  constexpr int D = TypeParam::value;
  auto t = Orthtree<D>::build(testing::clustered_points<D>(2000, 4, 1e-3, 4), {.capacity = 2});
  balance(t, {BalanceKind::corner});
  std::mt19937_64 rng(7);
  expect_queries_match(t, rng);
  // A query point far outside the root still finds the nearest point.
  Vec<D> far;
  far.fill(100.0);
  EXPECT_EQ(nearest_point(t, far), brute_nearest(t, far));
  QueryStats st;
  Box<D> b{Vec<D>{}, Vec<D>{}};
  b.hi.fill(0.5);
  points_in_box(t, b, &st);
  EXPECT_GT(st.nodes_visited, 0u);
  EXPECT_LT(st.points_tested, t.size());
}

}  // namespace
}  // namespace treemesh::tree
