// surface_distance.h: exact answers on a cube (its 6-tet Kuhn triangulation against a larger
// cube's surface), zero against itself, and the mesher's output within one finest cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "treemesh/core/error.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/geometry/tet_boundary.h"

namespace treemesh::mesh {
namespace {

Vec<3> corner(int i, double lo, double hi) {
  return {(i & 1) ? hi : lo, (i & 2) ? hi : lo, (i & 4) ? hi : lo};
}

/// The unit cube as six tets around the diagonal 0-7.
TetMesh kuhn_cube() {
  TetMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back(corner(i, 0, 1));
  int axes[3] = {0, 1, 2};
  do {
    const std::uint32_t a = 1u << axes[0], b = a | (1u << axes[1]);
    TetMesh::Cell c{0, a, b, 7};
    if (volume6(m, c) < 0) std::swap(c[2], c[3]);
    m.cells.push_back(c);
  } while (std::next_permutation(axes, axes + 3));
  m.cell_region.assign(m.cells.size(), 0);
  compute_tet_boundary(m);
  return m;
}

/// The surface of the cube [lo, hi]^3 as 12 triangles.
TriangleSurface cube_surface(double lo, double hi) {
  TriangleSurface s;
  for (int i = 0; i < 8; ++i) s.vertices.push_back(corner(i, lo, hi));
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  s.triangle_tag.assign(12, 0);
  return s;
}

TEST(SurfaceDistance, a_cube_against_a_larger_cube) {
  const TetMesh m = kuhn_cube();
  ASSERT_EQ(m.boundary.size(), 12u);
  const double d = 0.1;
  for (int refine : {0, 3}) {
    const SurfaceDistance r = boundary_distance(m, cube_surface(-d, 1 + d), refine);
    EXPECT_NEAR(r.mesh_to_input, d, 1e-12);                // every boundary point is d from a face
    EXPECT_NEAR(r.input_to_mesh, std::sqrt(3.0) * d, 1e-12);  // the outer corners
    EXPECT_NEAR(r.hausdorff(), std::sqrt(3.0) * d, 1e-12);
    EXPECT_NEAR(r.mean_mesh_to_input, d, 1e-12);
  }
  const SurfaceDistance same = boundary_distance(m, cube_surface(0, 1));
  EXPECT_LT(same.hausdorff(), 1e-12);
  EXPECT_THROW(boundary_distance(TetMesh{}, cube_surface(0, 1)), InputError);
}

TEST(SurfaceDistance, the_mesher_stays_within_a_cell_of_the_surface) {
  // A cube not aligned with the octree: its corners are rounded by stuffing, by less than a cell.
  TriangleSurface s = cube_surface(0.013, 0.971);
  Mesh3dParams p;
  p.min_size = 0.0625;
  Mesh3dStats st;
  const TetMesh m = mesh_surface(s, p, &st);
  const SurfaceDistance r = boundary_distance(m, s);
  EXPECT_GT(r.hausdorff(), 0.0);
  EXPECT_LT(r.hausdorff(), st.finest_side);
  EXPECT_LT(r.mean_mesh_to_input, 0.1 * st.finest_side);
}

}  // namespace
}  // namespace treemesh::mesh
