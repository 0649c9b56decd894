// The exact-boundary mode of the 3D mesher (mesh3d/feature_match.h) and its validator
// (check/exact_boundary.h) on the bundled mechanical parts (meshes/bracket.off: a block with a
// through hole; meshes/duct.obj: a rotated box with named groups) and on a faceted cylinder:
// the contract where it is met, and everywhere: a valid, conforming mesh, every dihedral angle
// at or above the angle floor, the proven range away from the feature band, every boundary
// vertex on the surface, and no failure without a named problem.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "support/paths.h"
#include "support/solids.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/exact_boundary.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_check.h"

namespace treemesh::mesh {
namespace {

struct ExactRun {
  TriangleSurface s;
  TetMesh m;
  Mesh3dStats st;
  ExactBoundaryReport contract;
};

ExactRun mesh_exact(TriangleSurface s, double min_size = 0) {
  ExactRun r;
  r.s = std::move(s);
  check_closed_surface(r.s);
  Mesh3dParams p;
  p.min_size = min_size;
  p.boundary = BoundaryMode::exact;
  r.m = mesh_surface(r.s, p, &r.st);
  const SurfaceIndex index(r.s);
  const SurfaceFeatures f = detect_features(r.s, index, p.features);
  const Box<3> bb = index.bbox();
  double diag = 0;
  for (int k = 0; k < 3; ++k) diag += (bb.hi[k] - bb.lo[k]) * (bb.hi[k] - bb.lo[k]);
  r.contract = check_exact_boundary(r.m, r.s, index, f, 1e-12 * std::sqrt(diag));
  return r;
}

TriangleSurface bundled(const char* name) {
  return io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/" + name);
}

/// What holds for every exact-mode mesh, met contract or not.
void expect_sound(const ExactRun& r) {
  const auto v = is_conforming(r.m);
  EXPECT_TRUE(v.ok) << v.message;
  const double floor = FeatureMatchParams{}.angle_floor;
  std::vector<char> moved(r.m.vertices.size(), 0);
  for (auto x : r.st.matching.moved) moved[x] = 1;
  for (std::size_t c = 0; c < r.m.cells.size(); ++c) {
    const CellQuality q = cell_quality(r.m, c);
    ASSERT_EQ(q.orientation, 1) << c;
    EXPECT_GE(q.min_angle, floor - 1e-9) << c;
    bool band = false;
    for (auto x : r.m.cells[c]) band = band || moved[x];
    if (!band) {  // the proven range of the default preset, untouched by the matching
      EXPECT_GE(q.min_angle, 9.3171 - 1e-9) << c;
      EXPECT_LE(q.max_angle, 161.6432 + 1e-9) << c;
    }
  }
  EXPECT_EQ(r.contract.vertices_off_surface, 0u) << r.contract.first_problem;
  EXPECT_LT(r.contract.max_surface_distance, 1e-12);
  // No silent failure: the contract fails only where the matcher named a problem, and the
  // validator's counts agree with the matcher's.
  const auto& fm = r.st.matching;
  if (!r.contract.ok) {
    EXPECT_GT(fm.problem_count, 0u) << r.contract.first_problem;
  }
  EXPECT_EQ(r.contract.corners_missing, fm.corners - fm.corners_matched);
  EXPECT_EQ(r.contract.curves_broken, fm.curves - fm.curves_matched) << r.contract.first_problem;
}

TEST(ExactBoundary, the_bracket_keeps_every_corner_curve_and_face) {
  const ExactRun r = mesh_exact(bundled("bracket.off"));
  expect_sound(r);
  EXPECT_TRUE(r.contract.ok) << r.contract.first_problem;
  EXPECT_EQ(r.st.matching.corners_matched, 8u);
  EXPECT_EQ(r.st.matching.curves_matched, r.st.matching.curves);
  EXPECT_EQ(r.st.matching.problem_count, 0u);
  // The angle target, met here after the feature band's optimisation (measured 18.50 /
  // 142.99): every dihedral angle in [18, 150].
  for (std::size_t c = 0; c < r.m.cells.size(); ++c) {
    const CellQuality q = cell_quality(r.m, c);
    EXPECT_GE(q.min_angle, 18) << c;
    EXPECT_LE(q.max_angle, 150) << c;
  }
}

TEST(ExactBoundary, a_faceted_cylinder_keeps_its_rim_loops) {
  const TriangleSurface s = testing::faceted_cylinder(24);
  const ExactRun r = mesh_exact(s, 0.0625);
  expect_sound(r);
  EXPECT_EQ(r.st.feature_curves, 2u);
  EXPECT_TRUE(r.contract.ok) << r.contract.first_problem;
}

TEST(ExactBoundary, the_rotated_duct_keeps_its_corners_and_group_names) {
  const ExactRun r = mesh_exact(bundled("duct.obj"), 0.0625);
  expect_sound(r);
  EXPECT_EQ(r.st.matching.corners_matched, 8u);
  EXPECT_EQ(r.m.marker_names,
            (std::map<int, std::string>{{0, "inlet"}, {1, "outlet"}, {2, "wall"}}));
  for (int k : r.m.boundary_marker) EXPECT_TRUE(k >= 0 && k <= 2) << k;
  EXPECT_TRUE(r.contract.ok) << r.contract.first_problem;
  EXPECT_EQ(r.st.matching.curves_matched, 12u);
}

TEST(ExactBoundary, is_deterministic) {
  const ExactRun a = mesh_exact(bundled("duct.obj"), 0.0625);
  const ExactRun b = mesh_exact(bundled("duct.obj"), 0.0625);
  EXPECT_EQ(a.m.vertices, b.m.vertices);
  EXPECT_EQ(a.m.cells, b.m.cells);
  EXPECT_EQ(a.m.boundary_marker, b.m.boundary_marker);
}

TEST(ExactBoundary, parameters_out_of_range) {
  TriangleSurface s = bundled("bracket.off");
  Mesh3dParams p;
  p.boundary = BoundaryMode::exact;
  p.matching.angle_floor = 60;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.angle_floor = 1;
  p.matching.search_radius = 0;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.search_radius = 2;
  p.matching.band_min_target = 61;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.band_min_target = 18;
  p.matching.band_max_target = 181;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.band_max_target = 150;
  p.features.feature_angle = 180;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
}

/// Corpus CAD models (skipped without ../shared): the optimisation's targets 18 / 150 degrees
/// on every tet, band or not; measured after curve vertices could slide and the tets outside
/// the targets joined the band (docs/mesh3d.md, "Exact boundaries"). A floor against
/// regressions where the target is not met yet.
TEST(ExactBoundary, corpus_cad_models_reach_the_angle_targets_where_they_did) {
  const std::filesystem::path dir =
      std::filesystem::path(treemesh::testing::shared_dir()) / "corpus" / "surfaces";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no corpus at " << dir;
  struct Case {
    const char* name;
    double min_floor, max_cap;
  };
  // Measured: fandisk [18.97, 146.80] (the target), anchor [18.86, 169.14] (4 tets above 150).
  for (const Case c : {Case{"fandisk.off", 18, 150}, Case{"anchor.off", 18, 170}}) {
    const ExactRun r = mesh_exact(io::read_surface((dir / c.name).string()));
    expect_sound(r);
    const QualityReport q = quality_report(r.m);
    EXPECT_GE(q.min_angle, c.min_floor) << c.name;
    EXPECT_LE(q.max_angle, c.max_cap) << c.name;
  }
}

}  // namespace
}  // namespace treemesh::mesh
