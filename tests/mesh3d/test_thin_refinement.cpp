// Local refinement near thin parts (Mesh3dParams::thin_levels; band_refine.h, thin_parts.h,
// stuffing's graded_surface): a rotated slab thinner than a cell and two boxes a third of a
// cell apart. With the refinement the slab keeps its volume and the boxes stay apart; without
// it the slab is lost or its boundary joined. Always: a conforming mesh, every tet positive, and
// every tet without a vertex of the refined band inside the preset's proven range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/boxes.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/core/error.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_check.h"

namespace treemesh::mesh {
namespace {

/// s rotated by angle a about z, then b about x.
TriangleSurface rotated(TriangleSurface s, double a, double b) {
  for (auto& p : s.vertices) {
    const double x = std::cos(a) * p[0] - std::sin(a) * p[1],
                 y = std::sin(a) * p[0] + std::cos(a) * p[1];
    const double y2 = std::cos(b) * y - std::sin(b) * p[2],
                 z2 = std::sin(b) * y + std::cos(b) * p[2];
    p = {x, y2, z2};
  }
  return s;
}

double volume(const TetMesh& m) {
  double v = 0;
  for (const auto& c : m.cells) v += volume6(m, c) / 6;
  return v;
}

/// The checks every run must pass; returns the tets outside the refined band.
void expect_valid(const TetMesh& m, const Mesh3dStats& st) {
  const auto conf = is_conforming(m);
  EXPECT_TRUE(conf.ok) << conf.message;
  std::vector<char> refined(m.vertices.size(), 0);
  for (auto v : st.refined_vertices) refined[v] = 1;
  std::size_t far = 0, far_out = 0;
  for (const auto& c : m.cells) {
    EXPECT_GT(volume6(m, c), 0);
    bool in_band = false;
    for (auto v : c) in_band = in_band || refined[v];
    if (in_band) continue;
    ++far;
    const auto a =
        dihedral_angles(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]);
    const double lo = *std::min_element(a.begin(), a.end()),
                 hi = *std::max_element(a.begin(), a.end());
    far_out += lo < stuffing::kMinDihedralSafe.min_dihedral - 1e-9 ||
               hi > stuffing::kMinDihedralSafe.max_dihedral + 1e-9;
  }
  EXPECT_GT(far, m.cells.size() / 2);
  EXPECT_EQ(far_out, 0u);
}

TEST(ThinRefinement, a_slab_thinner_than_a_cell_keeps_its_volume) {
  const double t = 0.05, h = 0.0625;
  const TriangleSurface s = rotated(testing::box_surface({0, 0, 0}, {1, 1, t}), 0.4, 0.3);
  check_closed_surface(s);
  Mesh3dParams p;
  p.min_size = h;
  Mesh3dStats plain, fine;
  const TetMesh m0 = mesh_surface(s, p, &plain);
  p.thin_levels = 3;
  const TetMesh m = mesh_surface(s, p, &fine);
  EXPECT_EQ(plain.thin_splits, 0u);
  EXPECT_GT(fine.thin_splits, 0u);
  EXPECT_EQ(fine.thin_triangles, 4u);  // the two large faces
  EXPECT_NEAR(fine.thinnest, t, 1e-9);
  // Split while the slab is less than two cells thick: h / 4, 3.2 cells across.
  EXPECT_EQ(fine.smallest_side, h / 4);
  EXPECT_EQ(fine.finest_side, h);
  expect_valid(m, fine);
  EXPECT_EQ(fine.non_manifold_edges, 0u);
  EXPECT_NEAR(volume(m), t, 0.03 * t);
  // Exact boundary: every corner kept, 11 of the 12 edges (measured: one edge, 3.2 small cells
  // from its parallel neighbour, is short), the boundary within a tenth of the finest side of
  // the slab, both ways (the target).
  p.boundary = BoundaryMode::exact;
  Mesh3dStats ex;
  const TetMesh me = mesh_surface(s, p, &ex);
  expect_valid(me, ex);
  EXPECT_EQ(ex.matching.corners_matched, 8u);
  EXPECT_GE(ex.matching.curves_matched + 1, ex.matching.curves);
  EXPECT_LT(boundary_distance(me, s, 2).hausdorff(), 0.1 * h);
  // Without refinement the slab, 0.8 cells thick, is meshed worse: lost volume or a repair.
  EXPECT_TRUE(plain.non_manifold_edges > 0 || std::abs(volume(m0) - t) > 0.05 * t ||
              boundary_distance(m0, s, 2).hausdorff() > 0.1 * h);
}

TEST(ThinRefinement, two_boxes_a_third_of_a_cell_apart_stay_apart) {
  const double h = 0.0625, gap = h / 3;
  TriangleSurface s;
  testing::add_box(s, {0, 0, 0}, {0.5, 0.5, 0.5});
  testing::add_box(s, {0.5 + gap, 0, 0}, {1, 0.5, 0.5});
  s = rotated(std::move(s), 0.25, 0.6);
  check_closed_surface(s);
  Mesh3dParams p;
  p.min_size = h;
  p.thin_levels = 3;
  Mesh3dStats st;
  const TetMesh m = mesh_surface(s, p, &st);
  EXPECT_GT(st.thin_splits, 0u);
  EXPECT_NEAR(st.thinnest, gap, 1e-9);
  expect_valid(m, st);
  EXPECT_EQ(st.non_manifold_edges, 0u);
  EXPECT_EQ(st.regions, 2u);
  EXPECT_NEAR(volume(m), 2 * 0.5 * 0.5 * (0.5 - gap), 0.02);
}

TEST(ThinRefinement, parameters) {
  const TriangleSurface s = testing::box_surface({0, 0, 0}, {1, 1, 1});
  Mesh3dParams p;
  p.thin_levels = 9;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.thin_levels = -1;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  // A cube has no thin part: the same mesh with and without.
  p.thin_levels = 2;
  Mesh3dStats st;
  const TetMesh a = mesh_surface(s, p, &st);
  EXPECT_EQ(st.thin_splits, 0u);
  EXPECT_TRUE(st.refined_vertices.empty());
  p.thin_levels = 0;
  const TetMesh b = mesh_surface(s, p);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.cells, b.cells);
}

}  // namespace
}  // namespace treemesh::mesh
