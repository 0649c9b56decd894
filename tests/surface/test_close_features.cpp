// Feature curves close to each other (surface/close_features.h): a slab's long edges are as
// close as the slab is thick, a cube's edges are close to none (they meet at right angles at
// the corners, which does not count), and boxes away from the close pieces see none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/boxes.h"
#include "treemesh/surface/close_features.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Box<3> around(const Vec<3>& p, double r) {
  return {{p[0] - r, p[1] - r, p[2] - r}, {p[0] + r, p[1] + r, p[2] + r}};
}

TEST(CloseFeatures, a_slabs_long_edges_are_as_close_as_it_is_thick_and_a_cubes_are_not_close) {
  const TriangleSurface slab = testing::box_surface({0, 0, 0}, {1, 1, 0.05});
  const SurfaceIndex index(slab);
  const SurfaceFeatures f = detect_features(slab, index);
  ASSERT_EQ(f.curves.size(), 12u);
  const CloseFeatures close(slab, f, 0.1);
  EXPECT_GT(close.pieces(), 0u);
  EXPECT_NEAR(close.closest(), 0.05, 1e-12);
  // Along the long edges (y = 0: z = 0 and z = 0.05), not at a face's centre, not far off.
  EXPECT_NEAR(close.distance_in(around({0.5, 0, 0.025}, 0.03)), 0.05, 1e-12);
  EXPECT_NEAR(close.distance_in(around({1, 0.5, 0.05}, 0.01)), 0.05, 1e-12);
  EXPECT_EQ(close.distance_in(around({0.5, 0.5, 0.05}, 0.1)), kInf);
  EXPECT_EQ(close.distance_in(around({0.5, 0.5, 2}, 0.5)), kInf);
  // Below the distance looked for: nothing.
  const CloseFeatures far(slab, f, 0.04);
  EXPECT_EQ(far.pieces(), 0u);
  EXPECT_EQ(far.closest(), kInf);

  const TriangleSurface cube = testing::box_surface({0, 0, 0}, {1, 1, 1});
  const SurfaceIndex ci(cube);
  const SurfaceFeatures cf = detect_features(cube, ci);
  const CloseFeatures none(cube, cf, 0.5);
  EXPECT_EQ(none.pieces(), 0u);
  EXPECT_EQ(none.distance_in(around({0, 0, 0}, 0.2)), kInf);
}

TEST(CloseFeatures, two_boxes_edges_a_narrow_gap_apart_are_close_across_it) {
  TriangleSurface s;
  testing::add_box(s, {0, 0, 0}, {1, 1, 1});
  testing::add_box(s, {1.02, 0, 0}, {2, 1, 1});
  const SurfaceIndex index(s);
  const SurfaceFeatures f = detect_features(s, index);
  const CloseFeatures close(s, f, 0.1);
  EXPECT_NEAR(close.closest(), 0.02, 1e-12);
  EXPECT_NEAR(close.distance_in(around({1.01, 0, 0.5}, 0.02)), 0.02, 1e-12);
  EXPECT_EQ(close.distance_in(around({0.5, 0.5, 1}, 0.2)), kInf);
}

}  // namespace
}  // namespace treemesh::mesh
