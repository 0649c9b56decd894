// Local refinement near thin parts (Mesh3dParams::thin_levels; band_refine.h, thin_parts.h,
// stuffing's graded_surface): a rotated slab thinner than a cell and two boxes a third of a
// cell apart. With the refinement the slab keeps its volume and the boxes stay apart; without
// it the slab is lost or its boundary joined. Always: a conforming mesh, every tet positive, and
// every tet without a vertex of the refined band inside the preset's proven range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "support/boxes.h"
#include "support/paths.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_deviation.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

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

/// The deviation rule (band_refine.h, surface_deviation.h): on a rotated box whose edges are not
/// features (a feature angle above their 90 degrees) the cells along its edges are refined and
/// nowhere else; with its edges as features no piece bends, and nothing is refined.
TEST(ThinRefinement, cells_are_refined_where_the_surface_bends_within_them_and_only_there) {
  const TriangleSurface s = rotated(testing::box_surface({0, 0, 0}, {1, 0.7, 0.5}), 0.4, 0.3);
  check_closed_surface(s);
  const SurfaceIndex index(s);
  FeatureParams soft;
  soft.feature_angle = 120;
  const SurfaceFeatures creases = detect_features(s, index), none = detect_features(s, index, soft);
  ASSERT_EQ(creases.edges.size(), 12u);
  ASSERT_EQ(none.edges.size(), 0u);
  const BandRoot root = band_root(index.bbox(), 0.0625);
  BandRefineParams p;
  p.origin = root.origin;
  p.side = root.side;
  p.depth = root.depth;
  p.extra_depth = 2;
  p.max_deviation = 0.3;
  for (const SurfaceFeatures* f : {&creases, &none}) {
    const SurfaceDeviation bend(s, f);
    p.deviation = [&](const Box<3>& b) { return bend.deviation_in(b); };
    std::size_t thin = 0, bent = 0;
    const tree::Octree t = refine_band(index, p, nullptr, &thin, &bent);
    EXPECT_EQ(thin, bent);
    if (f == &creases) {
      EXPECT_EQ(bent, 0u);
      EXPECT_EQ(t.depth(), root.depth);
      continue;
    }
    EXPECT_GT(bent, 0u);
    EXPECT_EQ(t.depth(), root.depth + 2);
    // Every leaf below the finest level is near an edge of the box: within 4 finest sides of
    // one of its 12 edges (the rule's box, the cell grown by two of its children's sides, is 3
    // finest sides wide at the finest level, and it sees a bend when it holds parts of two
    // faces, the edge between them inside it or not).
    const double hf = root.finest_side;
    std::size_t deep = 0;
    t.for_each_leaf([&](tree::NodeId n) {
      if (t.node(n).level <= root.depth) return;
      ++deep;
      const Box<3> b = t.cell(n);
      Vec<3> c;
      for (int a = 0; a < 3; ++a) c[a] = 0.5 * (b.lo[a] + b.hi[a]);
      double best = 1e300;
      for (const auto& e : creases.edges) {
        const Vec<3>&x = s.vertices[e.a], &y = s.vertices[e.b];
        double tt = 0, len2 = 0;
        for (int a = 0; a < 3; ++a)
          tt += (c[a] - x[a]) * (y[a] - x[a]), len2 += (y[a] - x[a]) * (y[a] - x[a]);
        tt = std::clamp(tt / len2, 0.0, 1.0);
        double d2 = 0;
        for (int a = 0; a < 3; ++a) d2 += std::pow(c[a] - x[a] - tt * (y[a] - x[a]), 2);
        best = std::min(best, std::sqrt(d2));
      }
      EXPECT_LT(best, 4 * hf);
    });
    EXPECT_GT(deep, 0u);
  }
}

/// fandisk (corpus; skipped without ../shared): its rounded edges narrower than a cell (turns of
/// 11-23 degrees between facets, below the feature angle, 56 degrees in half a cell) were cut
/// across by boundary triangles (0.13 finest sides off the input in exact mode, with or without
/// the thin-part rule); with the deviation rule they get finer cells and the boundary follows
/// them: measured 0.08.
TEST(ThinRefinement, the_deviation_rule_takes_fandisk_within_a_tenth_of_a_cell) {
  const std::filesystem::path file =
      std::filesystem::path(testing::shared_dir()) / "corpus" / "surfaces" / "fandisk.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no corpus at " << file;
  const TriangleSurface s = io::read_surface(file.string());
  Mesh3dParams p;
  p.boundary = BoundaryMode::exact;
  p.thin_levels = 2;
  double dist[2];
  for (int k = 0; k < 2; ++k) {
    p.max_deviation = k == 0 ? 0 : 0.3;
    Mesh3dStats st;
    const TetMesh m = mesh_surface(s, p, &st);
    EXPECT_EQ(st.deviation_splits > 0, k == 1);
    expect_valid(m, st);
    dist[k] = boundary_distance(m, s).hausdorff() / st.finest_side;
  }
  EXPECT_GT(dist[0], 0.1);
  EXPECT_LT(dist[1], 0.1);
}

/// anchor (corpus; skipped without ../shared): two edges of its square rod, 1.7 cells wide,
/// find no boundary path of their own at the band's size (30 of 32 curves, with or without the
/// thin-part rule); with close_features the cells along the rod's edges are refined and every
/// corner and curve is matched: the whole exact-boundary contract holds.
TEST(ThinRefinement, close_features_let_anchor_keep_every_curve) {
  const std::filesystem::path file =
      std::filesystem::path(testing::shared_dir()) / "corpus" / "surfaces" / "anchor.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no corpus at " << file;
  const TriangleSurface s = io::read_surface(file.string());
  Mesh3dParams p;
  p.boundary = BoundaryMode::exact;
  p.thin_levels = 2;
  for (const bool close : {false, true}) {
    p.close_features = close;
    Mesh3dStats st;
    const TetMesh m = mesh_surface(s, p, &st);
    // (The proven range away from the feature band is the exact-boundary tests' subject.)
    const auto conf = is_conforming(m);
    EXPECT_TRUE(conf.ok) << conf.message;
    for (const auto& c : m.cells) ASSERT_GT(volume6(m, c), 0);
    EXPECT_EQ(st.close_feature_pieces > 0, close);
    EXPECT_EQ(st.matching.corners_matched, st.matching.corners) << close;
    if (close)
      EXPECT_EQ(st.matching.curves_matched, st.matching.curves);
    else
      EXPECT_LT(st.matching.curves_matched, st.matching.curves);
  }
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
