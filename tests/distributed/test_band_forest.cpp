// The distributed band forest (distributed/band_forest.h) against the serial tree, on every rank
// count the ctest cases start (mpirun -n 1, 2, 3).
#include <gtest/gtest.h>
#include <p8est.h>
#include <p8est_algorithms.h>
#include <p8est_ghost.h>

#include <algorithm>
#include <numeric>

#include "distributed/mpi_support.h"
#include "treemesh/core/error.h"

namespace treemesh::testing {
namespace {

using distributed::BandForest;
using distributed::LeafKey;

class BandForestTest : public ::testing::TestWithParam<const char*> {};

TEST_P(BandForestTest, gathered_leaves_are_the_serial_refine_band_and_balance_leaves_in_order) {
  const auto s = mpi_input(GetParam());
  const mesh::SurfaceIndex index(s);
  for (double scale : {1.0, 0.5}) {
    auto p = band_params(index);
    if (scale != 1.0) p = band_params(index, std::ldexp(p.side, -p.depth) * scale);
    const BandForest f(MPI_COMM_WORLD, index, p);
    EXPECT_TRUE(p8est_is_valid(f.forest()));
    EXPECT_TRUE(p8est_is_balanced(f.forest(), P8EST_CONNECT_EDGE));
    const auto all = distributed::gather_leaves(f);
    const auto ref = serial_leaves(index, p);
    EXPECT_EQ(all.size(), ref.size());
    EXPECT_TRUE(all == ref) << "depth " << p.depth;
    EXPECT_EQ(f.global_leaves(), static_cast<std::int64_t>(ref.size()));
    // The local leaves are the slice [first_leaf, first_leaf + local_leaves) of the order.
    const auto mine = f.leaves();
    ASSERT_LE(f.first_leaf() + f.local_leaves(), static_cast<std::int64_t>(ref.size()));
    EXPECT_TRUE(std::equal(mine.begin(), mine.end(), ref.begin() + f.first_leaf()));
  }
}

TEST_P(BandForestTest, weighted_partition_gives_every_rank_its_share_within_one_leaf) {
  const auto s = mpi_input(GetParam());
  const mesh::SurfaceIndex index(s);
  const auto p = band_params(index);
  const BandForest f(MPI_COMM_WORLD, index, p);
  std::int64_t mine = 0;
  for (const auto& k : f.leaves()) mine += f.weight(k);
  const auto per_rank = all_gather(mine);
  // The serial sum of the same weights (the centre's side, the level) over the serial leaves.
  std::int64_t total = 0, wmax = 0;
  for (const auto& k : serial_leaves(index, p)) {
    const int w = f.weight(k);
    EXPECT_GE(w, 1);
    total += w;
    wmax = std::max<std::int64_t>(wmax, w);
  }
  EXPECT_EQ(std::accumulate(per_rank.begin(), per_rank.end(), std::int64_t{0}), total);
  const auto P = static_cast<std::int64_t>(per_rank.size());
  for (std::size_t r = 0; r < per_rank.size(); ++r)
    EXPECT_LE(std::abs(per_rank[r] * P - total), 2 * wmax * P)
        << "rank " << r << " has weight " << per_rank[r] << " of " << total;
  // The weights separate the work: inside and band leaves weigh more than outside ones.
  EXPECT_GT(distributed::leaf_weight(true, false), distributed::leaf_weight(false, false));
  EXPECT_GT(distributed::leaf_weight(false, true), distributed::leaf_weight(false, false));
}

INSTANTIATE_TEST_SUITE_P(Inputs, BandForestTest, ::testing::Values("torus", "cylinder", "shell"));

TEST(BandForest, a_depth_beyond_one_p4est_tree_is_refused_with_the_limit) {
  const auto s = mpi_input("cylinder");
  const mesh::SurfaceIndex index(s);
  auto p = band_params(index);
  p.depth = 19;
  try {
    BandForest f(MPI_COMM_WORLD, index, p);
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("depth 19, more than one p4est tree holds (18)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace treemesh::testing
