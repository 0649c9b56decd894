// Thin walls and narrow gaps of a surface (surface/thin_parts.h) on boxes whose answers are
// known: a slab's large faces are thin by its thickness, a gap between two boxes by its width,
// a cube is thin nowhere, and boxes away from the thin parts see none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/boxes.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_index.h"
#include "treemesh/surface/thin_parts.h"

namespace treemesh::mesh {
namespace {

using testing::add_box;
using testing::box_surface;

constexpr double kInf = std::numeric_limits<double>::infinity();

Box<3> around(const Vec<3>& p, double r) {
  return {{p[0] - r, p[1] - r, p[2] - r}, {p[0] + r, p[1] + r, p[2] + r}};
}

TEST(ThinParts, a_slab_is_as_thin_as_it_is_thick_and_a_cube_is_not_thin) {
  const TriangleSurface slab = box_surface({0, 0, 0}, {1, 1, 0.05});
  check_closed_surface(slab);
  const SurfaceIndex index(slab);
  const ThinParts thin(slab, index, 0.2);
  // The two large faces (4 triangles) are thin as a whole: 0.05 from each other.
  EXPECT_EQ(thin.thin_triangles(), 4u);
  EXPECT_EQ(thin.thin_pieces(), 4u);
  EXPECT_NEAR(thin.thinnest(), 0.05, 1e-9);
  EXPECT_NEAR(thin.thickness_in(around({0.5, 0.5, 0.05}, 0.01)), 0.05, 1e-9);
  EXPECT_NEAR(thin.thickness_in(around({0.9, 0.1, 0}, 0.01)), 0.05, 1e-9);
  EXPECT_EQ(thin.thickness_in(around({0.5, 0.5, 0.5}, 0.1)), kInf);  // above the slab
  // Below max_distance only: with 0.04 nothing is thin.
  const ThinParts thick(slab, index, 0.04);
  EXPECT_EQ(thick.thin_triangles() + thick.thin_pieces(), 0u);
  EXPECT_EQ(thick.thickness_in(around({0.5, 0.5, 0.05}, 0.01)), kInf);

  const TriangleSurface cube = box_surface({0, 0, 0}, {1, 1, 1});
  const SurfaceIndex ci(cube);
  const ThinParts none(cube, ci, 0.5);
  EXPECT_EQ(none.thin_triangles() + none.thin_pieces(), 0u);
  EXPECT_EQ(none.thinnest(), kInf);
  EXPECT_EQ(none.thickness_in(around({0.5, 0.5, 0.5}, 1)), kInf);
}

TEST(ThinParts, a_narrow_gap_between_two_boxes_is_thin_by_its_width) {
  TriangleSurface s;
  add_box(s, {0, 0, 0}, {1, 1, 1});
  add_box(s, {1.03, 0, 0}, {2, 1, 1});
  check_closed_surface(s);
  const SurfaceIndex index(s);
  const ThinParts thin(s, index, 0.1);
  EXPECT_EQ(thin.thin_triangles(), 4u);  // the two facing faces
  EXPECT_NEAR(thin.thinnest(), 0.03, 1e-9);
  EXPECT_NEAR(thin.thickness_in(around({1.015, 0.5, 0.5}, 0.02)), 0.03, 1e-9);
  EXPECT_EQ(thin.thickness_in(around({0.5, 0.5, 1}, 0.05)), kInf);  // a top face
  EXPECT_GE(thin.thinnest_at()[0], 1.0 - 1e-12);
  EXPECT_LE(thin.thinnest_at()[0], 1.03 + 1e-12);
}

/// A prism along z whose cross-section is the triangle (0,0), (L,0), (L, L tan(angle)): a wedge
/// of `angle` degrees at x = 0.
TriangleSurface wedge(double angle) {
  TriangleSurface s;
  const double L = 1, w = L * std::tan(angle * M_PI / 180);
  s.vertices = {{0, 0, 0}, {L, 0, 0}, {L, w, 0}, {0, 0, 1}, {L, 0, 1}, {L, w, 1}};
  s.triangles = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3},
                 {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
  return s;
}

TEST(ThinParts, a_wedge_of_80_degrees_is_not_thin_one_of_50_is) {
  // The other face of a wedge counts only when it faces the sample (normals more than 120
  // degrees apart): an 80-degree crease is a crease, not a thin part; 50 degrees is thin near
  // its edge.
  for (double angle : {80.0, 50.0}) {
    const TriangleSurface s = wedge(angle);
    check_closed_surface(s);
    const SurfaceIndex index(s);
    const ThinParts thin(s, index, 0.05);
    // Near the wedge's edge at x = 0 (the prism's other corners, 90 and 10 or 40 degrees, are
    // far away).
    const double t = thin.thickness_in(around({0.01, 0.005, 0.5}, 0.02));
    if (angle == 80.0)
      EXPECT_EQ(t, kInf);
    else
      EXPECT_LT(t, 0.05);
  }
}

TEST(ThinParts, a_wedge_is_thin_only_near_its_sharp_edge) {
  // A prism with a 10-degree wedge along z: thickness grows from the edge, so only pieces near
  // the edge are thin, along all of it, and only boxes near it see them.
  TriangleSurface s;
  const double L = 1, w = L * std::tan(10 * M_PI / 180);
  s.vertices = {{0, 0, 0}, {L, 0, 0}, {L, w, 0}, {0, 0, 1}, {L, 0, 1}, {L, w, 1}};
  s.triangles = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3},
                 {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
  check_closed_surface(s);
  const SurfaceIndex index(s);
  const ThinParts thin(s, index, 0.05);
  EXPECT_GT(thin.thin_pieces(), thin.thin_triangles());
  EXPECT_LT(thin.thinnest(), 0.05);
  for (double z : {0.03, 0.26, 0.5, 0.77, 0.97}) {
    const double t = thin.thickness_in(around({0.05, 0.005, z}, 0.02));
    EXPECT_LT(t, 0.05) << z;
    EXPECT_GT(t, 0) << z;
  }
  EXPECT_EQ(thin.thickness_in(around({0.9, 0.1, 0.5}, 0.05)), kInf);
}

}  // namespace
}  // namespace treemesh::mesh
