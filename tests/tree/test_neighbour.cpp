// Neighbour finding (generalised NordNachbar) against a brute-force search, all directions.
#include <gtest/gtest.h>

#include "support/point_sets.h"
#include "support/tree_oracles.h"
#include "treemesh/tree/neighbour.h"

namespace treemesh::tree {
namespace {

template <class T>
class NeighbourTest : public ::testing::Test {};
template <int D>
struct DimT {
  static constexpr int value = D;
};
using Dims = ::testing::Types<DimT<2>, DimT<3>>;
TYPED_TEST_SUITE(NeighbourTest, Dims);

TYPED_TEST(NeighbourTest, equals_brute_force_on_random_trees_in_every_direction) {
  constexpr int D = TypeParam::value;
  const auto dirs = directions<D>();
  ASSERT_EQ(dirs.size(), D == 2 ? 8u : 26u);
  std::size_t checked = 0, found = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    auto pts = seed % 2 ? testing::uniform_points<D>(D == 2 ? 120 : 60, seed)
                        : testing::clustered_points<D>(D == 2 ? 120 : 60, 3, 1e-3, seed);
    auto t = Orthtree<D>::build(pts, {.capacity = 1 + seed % 3});
    const auto nodes = testing::all_nodes(t);
    for (auto v : nodes) {
      for (const auto& d : dirs) {
        const auto got = neighbour<D>(t, v, d);
        const auto want = testing::brute_neighbour<D>(t, nodes, v, d);
        ASSERT_EQ(got.has_value(), want.has_value()) << "node " << v;
        if (got) {
          ASSERT_EQ(*got, *want) << "node " << v;
          EXPECT_LE(t.node(*got).level, t.node(v).level);
          ++found;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(found, checked / 2);
}

TEST(NeighbourTest2D, north_neighbour_matches_the_lecture_example) {
  // Root [0,4]^2, points force the SW quadrant to split twice.
  std::vector<Vec<2>> pts{{0.1, 0.1}, {0.6, 0.6}, {3.5, 3.5}};
  auto t = Quadtree::build(pts, {0.0, 0.0}, 4.0, {.capacity = 1});
  const NodeId sw = t.child(t.root(), 0);
  const NodeId nw = t.child(t.root(), 2);
  // North of the SW quadrant is the NW quadrant (lecture step 2).
  EXPECT_EQ(face_neighbour<2>(t, sw, 1, +1), nw);
  // North of a small cell in SW's NW child is found through the parent (steps 4-5): a leaf.
  const NodeId sw_nw = t.child(sw, 2);
  ASSERT_TRUE(t.is_leaf(sw_nw));
  EXPECT_EQ(face_neighbour<2>(t, sw_nw, 1, +1), nw);
  // The root and cells on the root's north side have no north neighbour.
  EXPECT_FALSE(face_neighbour<2>(t, t.root(), 1, +1).has_value());
  EXPECT_FALSE(face_neighbour<2>(t, nw, 1, +1).has_value());
}

}  // namespace
}  // namespace treemesh::tree
