// The default boundary mode (mesh3d/boundary_choice.h): exact where the input asks for its
// features (group borders) or has creases spaced like a designed part's, smooth on a smooth
// surface and on a scan-like one whose creases are noise with a corner every cell or so.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "support/boxes.h"
#include "support/paths.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/boundary_choice.h"

namespace treemesh::mesh {
namespace {

TriangleSurface torus() {
  return io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/torus.off");
}

TEST(BoundaryChoice, a_box_has_a_designed_parts_creases_and_is_exact) {
  const TriangleSurface s = treemesh::testing::box_surface({0, 0, 0}, {2, 1, 1});
  const double cell = first_finest_side(s, 0);
  EXPECT_EQ(cell, 0.0625);  // 2 / 32
  const BoundaryChoice c = default_boundary(s, {}, cell);
  EXPECT_EQ(c.mode, BoundaryMode::exact);
  EXPECT_EQ(c.group_border_edges, 0u);
  EXPECT_EQ(c.feature_corners, 8u);
  EXPECT_EQ(c.feature_curves, 12u);
  EXPECT_NEAR(c.feature_length_cells, 16 / cell, 1e-9);  // 4 x 2 + 8 x 1
  EXPECT_NEAR(c.corners_per_cell, 8 / (16 / cell), 1e-12);
  EXPECT_NE(c.reason.find("a corner every 32.0 cells"), std::string::npos) << c.reason;
  // No feature angle: nothing asks for the creases.
  FeatureParams off;
  off.feature_angle = 0;
  EXPECT_EQ(default_boundary(s, off, cell).mode, BoundaryMode::smooth);
  // Ten times finer cells than the box's: still exact; a cell as large as the box: a corner
  // every 2 cells, smooth.
  EXPECT_EQ(default_boundary(s, {}, cell / 10).mode, BoundaryMode::exact);
  EXPECT_EQ(default_boundary(s, {}, 1.0).mode, BoundaryMode::smooth);
}

TEST(BoundaryChoice, groups_that_meet_make_it_exact_whatever_the_creases) {
  TriangleSurface s = treemesh::testing::box_surface({0, 0, 0}, {1, 1, 1});
  s.triangle_tag.assign(s.triangles.size(), 0);
  s.triangle_tag[0] = s.triangle_tag[1] = 1;  // one face
  FeatureParams off;
  off.feature_angle = 0;
  const BoundaryChoice c = default_boundary(s, off, 1.0);
  EXPECT_EQ(c.mode, BoundaryMode::exact);
  EXPECT_EQ(c.group_border_edges, 4u);
  EXPECT_EQ(c.reason, "4 edges between boundary groups");
}

TEST(BoundaryChoice, a_smooth_surface_and_a_noisy_one_are_smooth) {
  const TriangleSurface s = torus();
  const double cell = first_finest_side(s, 0);
  const BoundaryChoice smooth = default_boundary(s, {}, cell);
  EXPECT_EQ(smooth.mode, BoundaryMode::smooth);
  EXPECT_EQ(smooth.feature_curves, 0u);
  EXPECT_EQ(smooth.reason, "no feature curves, no boundary groups");
  // A scan's noise: every vertex moved by up to a fifth of the cell, so that creases of 30
  // degrees and more run in short pieces between many corners.
  TriangleSurface noisy = s;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2 * cell, 0.2 * cell);
  for (auto& p : noisy.vertices)
    for (int a = 0; a < 3; ++a) p[a] += u(rng);
  const BoundaryChoice c = default_boundary(noisy, {}, cell);
  EXPECT_GT(c.feature_curves, 10u);
  EXPECT_GT(c.corners_per_cell, kExactDefaultCornersPerCell);
  EXPECT_EQ(c.mode, BoundaryMode::smooth) << c.reason;
  EXPECT_NE(c.reason.find("as on scans"), std::string::npos) << c.reason;
  EXPECT_THROW(default_boundary(s, {}, 0), ParameterError);
}

}  // namespace
}  // namespace treemesh::mesh
