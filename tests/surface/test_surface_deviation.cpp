// How far the surface in a box is from flat (surface/surface_deviation.h), on solids whose
// answers are known: a face of a cube is flat however the box sits on it, a cube's edge bends
// by the value worked out below unless it is a feature edge, and a faceted cylinder deviates
// by about its sag, a quarter of it in a box half as wide.
#include <gtest/gtest.h>

#include <cmath>

#include "support/boxes.h"
#include "support/solids.h"
#include "treemesh/surface/surface_deviation.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {
namespace {

Box<3> around(const Vec<3>& p, double r) {
  return {{p[0] - r, p[1] - r, p[2] - r}, {p[0] + r, p[1] + r, p[2] + r}};
}

TEST(SurfaceDeviation, a_flat_face_is_flat_and_an_edge_bends_unless_it_is_a_feature) {
  const TriangleSurface cube = testing::box_surface({0, 0, 0}, {1, 1, 1});
  const SurfaceIndex index(cube);
  const SurfaceFeatures f = detect_features(cube, index);
  ASSERT_EQ(f.edges.size(), 12u);
  const SurfaceDeviation joined(cube, nullptr), split(cube, &f);
  // Inside the face z = 1, away from its edges, and on its diagonal (two triangles): flat.
  EXPECT_NEAR(joined.deviation_in(around({0.5, 0.5, 1}, 0.1)), 0, 1e-12);
  EXPECT_NEAR(joined.deviation_in(around({0.3, 0.3, 1}, 0.05)), 0, 1e-12);
  // Nothing in the box: 0.
  EXPECT_EQ(joined.deviation_in(around({0.5, 0.5, 0.5}, 0.2)), 0);
  // The box x in [0.4, 0.6], y, z in [0.9, 1.1] around the edge y = z = 1: two strips of area
  // 0.02, mean normal (0, 1, 1) / sqrt 2 through (0.5, 0.975, 0.975); every corner of the
  // strips is 0.05 / sqrt 2 from that plane.
  const Box<3> edge{{0.4, 0.9, 0.9}, {0.6, 1.1, 1.1}};
  EXPECT_NEAR(joined.deviation_in(edge), 0.05 / std::sqrt(2.0), 1e-12);
  // With the features, the two faces are separate pieces, each flat.
  EXPECT_NEAR(split.deviation_in(edge), 0, 1e-12);
  // A corner: three flat pieces.
  EXPECT_NEAR(split.deviation_in(around({1, 1, 1}, 0.1)), 0, 1e-12);
  EXPECT_GT(joined.deviation_in(around({1, 1, 1}, 0.1)), 0.03);
}

TEST(SurfaceDeviation,
     a_cylinder_deviates_by_about_its_sag_which_falls_with_the_square_of_the_box) {
  // 512 sides of radius 1: each side's own sag is 1 - cos(pi / 512) = 1.9e-5, far below the
  // boxes' (L = 0.2: 1 - cos(asin(0.1)) = 5.0e-3).
  const TriangleSurface cyl = testing::faceted_cylinder(512);
  const SurfaceDeviation d(cyl, nullptr);
  for (const double half : {0.1, 0.05}) {
    const double sag = 1 - std::cos(std::asin(half));
    const double dev = d.deviation_in(around({1, 0, 1}, half));
    // The arc in the box reaches from its mean plane to its top or its ends: between a third
    // and the whole of the sag.
    EXPECT_GT(dev, sag / 3) << half;
    EXPECT_LT(dev, sag) << half;
  }
  const double big = d.deviation_in(around({1, 0, 1}, 0.1));
  const double small = d.deviation_in(around({1, 0, 1}, 0.05));
  EXPECT_NEAR(small / big, 0.25, 0.02);
}

}  // namespace
}  // namespace treemesh::mesh
