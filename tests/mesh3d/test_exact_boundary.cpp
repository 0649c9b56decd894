// The exact-boundary mode of the 3D mesher (mesh3d/feature_match.h) and its validator
// (check/exact_boundary.h) on the bundled mechanical parts (meshes/bracket.off: a block with a
// through hole; meshes/duct.obj: a rotated box with named groups) and on a faceted cylinder:
// the contract where it is met, and everywhere: a valid, conforming mesh, every dihedral angle
// at or above the angle floor, the proven range away from the feature band, every boundary
// vertex on the surface, and no failure without a named problem.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "support/boxes.h"
#include "support/paths.h"
#include "support/solids.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/exact_boundary.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/group_index.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {
namespace {

struct ExactRun {
  TriangleSurface s;
  TetMesh m;
  Mesh3dStats st;
  ExactBoundaryReport contract;
};

ExactRun mesh_exact(TriangleSurface s, double min_size = 0, Mesh3dParams p = {}) {
  ExactRun r;
  r.s = std::move(s);
  check_closed_surface(r.s);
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
  for (auto x : r.st.refined_vertices) moved[x] = 1;  // local refinement: no proof there either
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
  // A loop has no ends, but no gap either: a rim vertex moved off its curve (a tenth of a
  // cell outward) breaks its loop for the validator.
  const SurfaceIndex index(r.s);
  const SurfaceFeatures f = detect_features(r.s, index, FeatureParams{});
  TetMesh moved = r.m;
  std::size_t rim = moved.vertices.size();
  for (const auto& t : moved.boundary)
    for (auto v : t)
      if (rim == moved.vertices.size() && std::abs(moved.vertices[v][2] - 2) < 1e-12 &&
          std::hypot(moved.vertices[v][0], moved.vertices[v][1]) > 0.9)
        rim = v;
  ASSERT_LT(rim, moved.vertices.size());
  moved.vertices[rim][2] -= 0.1 * 0.0625;
  const ExactBoundaryReport broken = check_exact_boundary(moved, r.s, index, f, 1e-12);
  EXPECT_GE(broken.curves_broken, 1u);
}

/// The samples of input feature edges (11 per edge, as ../shared/tools/check_exact.py takes
/// them) farther than 5% of the median boundary edge from every mesh boundary edge (the
/// checker's tolerance for chords on curved creases): how often the mesh's chords leave a
/// curved feature curve.
std::size_t samples_off_chords(const ExactRun& r) {
  const SurfaceIndex index(r.s);
  const SurfaceFeatures f = detect_features(r.s, index, FeatureParams{});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : r.m.boundary)
    for (int k = 0; k < 3; ++k)
      edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> len;
  for (const auto& [u, v] : edges) {
    double d = 0;
    for (int a = 0; a < 3; ++a)
      d += (r.m.vertices[u][a] - r.m.vertices[v][a]) * (r.m.vertices[u][a] - r.m.vertices[v][a]);
    len.push_back(std::sqrt(d));
  }
  std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
  const double tol = 0.05 * len[len.size() / 2];
  std::size_t off = 0;
  for (const auto& e : f.edges)
    for (int i = 0; i <= 10; ++i) {
      Vec<3> x;
      for (int a = 0; a < 3; ++a)
        x[a] = r.s.vertices[e.a][a] + i / 10.0 * (r.s.vertices[e.b][a] - r.s.vertices[e.a][a]);
      double best = 1e300;
      for (const auto& [u, v] : edges) {
        const Vec<3> q = closest_on_segment(x, r.m.vertices[u], r.m.vertices[v]);
        double d = 0;
        for (int a = 0; a < 3; ++a) d += (q[a] - x[a]) * (q[a] - x[a]);
        best = std::min(best, d);
      }
      off += std::sqrt(best) > tol;
    }
  return off;
}

TEST(ExactBoundary, chords_on_curved_rims_are_split_at_the_input_vertices) {
  // Rims of 96 segments meshed at a coarse size: a chord spans several input vertices and
  // misses the circle by up to its sagitta.
  const TriangleSurface s = testing::faceted_cylinder(96);
  Mesh3dParams off;
  off.chords.tolerance = 0;
  // Measured: 496 samples off the chords without splitting, 31 with (30 splits).
  const ExactRun before = mesh_exact(s, 0.5, off);
  const ExactRun r = mesh_exact(s, 0.5);
  expect_sound(r);
  EXPECT_TRUE(r.contract.ok) << r.contract.first_problem;
  EXPECT_EQ(before.st.chords.splits, 0u);
  EXPECT_GT(r.st.chords.chords_over, 0u);
  EXPECT_GT(r.st.chords.splits, 0u);
  // The inserted vertices (appended after matching; the optimisation adds none) are input rim
  // vertices, exactly where they were put (split vertices are fixed).
  const std::size_t inserted = r.st.chords.splits - r.st.chords.snaps;
  for (std::size_t v = r.m.vertices.size() - inserted; v < r.m.vertices.size(); ++v) {
    const auto& x = r.m.vertices[v];
    const bool on_rim = std::find(s.vertices.begin(), s.vertices.end(), x) != s.vertices.end() &&
                        (x[2] == 0 || x[2] == 2);
    EXPECT_TRUE(on_rim) << v;
  }
  const std::size_t off_before = samples_off_chords(before), off_now = samples_off_chords(r);
  EXPECT_LT(off_now, off_before / 2) << off_now << " against " << off_before;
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

TEST(ExactBoundary, a_rod_too_thin_for_its_curves_is_meshed_again_with_local_refinement) {
  // A square rod 1.6 cells across: the first run misses two of its twelve curves (their paths
  // compete for the same boundary vertices); the retry, refined near the close curves, keeps
  // every one.
  const TriangleSurface s = testing::box_surface({0, 0, 0}, {1, 0.2, 0.2});
  Mesh3dParams once;
  once.retry_levels = 0;
  const ExactRun first = mesh_exact(s, 0.125, once);
  expect_sound(first);
  EXPECT_FALSE(first.st.retry.tried);
  const std::size_t missed = (first.st.matching.corners - first.st.matching.corners_matched) +
                             (first.st.matching.curves - first.st.matching.curves_matched);
  ASSERT_GT(missed, 0u);
  const ExactRun r = mesh_exact(s, 0.125);
  expect_sound(r);
  EXPECT_TRUE(r.st.retry.tried);
  EXPECT_TRUE(r.st.retry.kept);
  EXPECT_EQ(r.st.retry.missed_first, missed);
  EXPECT_EQ(r.st.retry.missed_refined, 0u);
  EXPECT_EQ(r.st.thin_levels, 2);
  EXPECT_TRUE(r.st.close_features);
  EXPECT_TRUE(r.contract.ok) << r.contract.first_problem;
  // No retry above its bounds: the first run's tets, the missed features.
  Mesh3dParams big = {};
  big.retry_max_tets = first.m.cells.size() - 1;
  EXPECT_FALSE(mesh_exact(s, 0.125, big).st.retry.tried);
  Mesh3dParams many = {};
  many.retry_max_missed = missed - 1;
  EXPECT_FALSE(mesh_exact(s, 0.125, many).st.retry.tried);
  // A retry refused by a limit keeps the first run and says why.
  Mesh3dParams capped;
  capped.limits.max_tets = first.m.cells.size() + first.m.cells.size() / 2;
  const ExactRun c = mesh_exact(s, 0.125, capped);
  EXPECT_TRUE(c.st.retry.tried);
  EXPECT_FALSE(c.st.retry.refused.empty()) << r.m.cells.size() << " " << first.m.cells.size();
  EXPECT_FALSE(c.st.retry.kept);
  EXPECT_EQ(c.m.cells, first.m.cells);
}

TEST(ExactBoundary, is_deterministic) {
  const ExactRun a = mesh_exact(bundled("duct.obj"), 0.0625);
  const ExactRun b = mesh_exact(bundled("duct.obj"), 0.0625);
  EXPECT_EQ(a.m.vertices, b.m.vertices);
  EXPECT_EQ(a.m.cells, b.m.cells);
  EXPECT_EQ(a.m.boundary_marker, b.m.boundary_marker);
}

/// The band's optimisation runs on a part of the mesh (sub_mesh.h, band_part_rings): the same
/// mesh, byte for byte, as on the whole mesh, for every number of rings, including 0, where
/// the flips reach beyond the part and the run starts again on a larger one.
TEST(ExactBoundary, the_band_optimised_on_a_part_is_the_band_optimised_on_the_whole_mesh) {
  for (const char* name : {"duct.obj"}) {
    Mesh3dParams whole;
    whole.matching.band_part_rings = -1;
    const ExactRun w = mesh_exact(bundled(name), 0.125, whole);
    EXPECT_EQ(w.st.band_part.runs, 1);
    EXPECT_GT(w.st.flips.flips23 + w.st.flips.edge_removals, 0u) << name << ": nothing flipped";
    // (measured: rings 0 started again once, on 6931 of 13365 tets; rings 2 ran on 10100)
    int most_runs = 0;
    for (int rings : {0, 1, 2}) {
      Mesh3dParams p;
      p.matching.band_part_rings = rings;
      const ExactRun r = mesh_exact(bundled(name), 0.125, p);
      EXPECT_LT(r.st.band_part.tets, w.st.band_part.tets) << name << " rings " << rings;
      EXPECT_EQ(r.m.vertices, w.m.vertices) << name << " rings " << rings;
      EXPECT_EQ(r.m.cells, w.m.cells) << name << " rings " << rings;
      EXPECT_EQ(r.m.boundary, w.m.boundary) << name << " rings " << rings;
      EXPECT_EQ(r.m.boundary_marker, w.m.boundary_marker) << name << " rings " << rings;
      EXPECT_EQ(r.st.smooth.moves, w.st.smooth.moves) << name << " rings " << rings;
      EXPECT_EQ(r.st.flips.bad_after, w.st.flips.bad_after) << name << " rings " << rings;
      most_runs = std::max(most_runs, r.st.band_part.runs);
    }
    EXPECT_GT(most_runs, 1) << name << ": no run started again on a larger part";
  }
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
  p.matching.release_rounds = 9;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.release_rounds = -1;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.release_rounds = 3;
  p.matching.band_part_rings = -2;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.band_part_rings = 65;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  p.matching.band_part_rings = 2;
  p.features.feature_angle = 180;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
}

/// --smooth with the exact boundary: after the band's own optimisation, the smoothing pass over
/// the whole mesh with corners and curve vertices pinned: the contract still holds and the
/// dihedral range only narrows (it was wider than the exact mode's alone before stop 24:
/// fandisk [17.35, 169.19] against [18.97, 146.80]). Measured: bracket [18.50, 142.99] ->
/// [22.41, 137.12], duct at 0.125 [17.94, 149.10] -> [24.77, 133.92].
TEST(ExactBoundary, the_smoothing_pass_narrows_the_range_and_keeps_the_contract) {
  struct Case {
    const char* name;
    double min_size;
  };
  for (const Case c : {Case{"bracket.off", 0}, Case{"duct.obj", 0.125}}) {
    SCOPED_TRACE(c.name);
    const ExactRun plain = mesh_exact(bundled(c.name), c.min_size);
    Mesh3dParams p;
    p.smooth = true;
    const ExactRun smooth = mesh_exact(bundled(c.name), c.min_size, p);
    expect_sound(smooth);
    EXPECT_EQ(smooth.contract.ok, plain.contract.ok) << smooth.contract.first_problem;
    EXPECT_EQ(smooth.st.matching.corners_matched, plain.st.matching.corners_matched);
    EXPECT_EQ(smooth.st.matching.curves_matched, plain.st.matching.curves_matched);
    const QualityReport a = quality_report(plain.m), b = quality_report(smooth.m);
    EXPECT_GE(b.min_angle, a.min_angle - 1e-9);
    EXPECT_LE(b.max_angle, a.max_angle + 1e-9);
    EXPECT_GT(b.min_angle - a.min_angle + a.max_angle - b.max_angle, 0.5);  // it did something
    std::printf("%s: [%.2f, %.2f] -> [%.2f, %.2f]\n", c.name, a.min_angle, a.max_angle, b.min_angle,
                b.max_angle);
  }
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
    bool every_feature;  // every corner and curve matched: the whole contract holds
  };
  // Measured: fandisk [18.97, 144.61] with all 25 corners and 35 curves matched (the issue's
  // target), anchor [19.16, 141.58] (2 of 32 curves short, where features are closer than two
  // cells). Anchor was [18.10, 170.47] before chords were split by a face vertex moved onto the
  // curve (curve_chords.h, snap: a vertex just inside a chord made a boundary triangle with a
  // 170-degree angle), and its chords' splits at new vertices refused there.
  // With the retry (Mesh3dParams::retry_levels, the default), anchor's first run misses them
  // and the second, refined near the close curves, matches every one: [18.65, 150.81] (its
  // band takes four rounds of smoothing and flips; [18.01, 153.80] with two).
  // Pipe, whose curves are loops, was [7.77, 171.03] with every curve kept until a loop's anchor
  // could be cut as an ear (feature_match.cpp, place_on_curve): [20.60, 137.27].
  struct Run {
    Case c;
    int retry_levels;
  };
  for (const Run run :
       {Run{{"fandisk.off", 18, 150, true}, 2}, Run{{"anchor.off", 18, 150, false}, 0},
        Run{{"anchor.off", 18, 151, true}, 2}, Run{{"pipe.off", 18, 150, true}, 2}}) {
    const Case& c = run.c;
    Mesh3dParams p;
    p.retry_levels = run.retry_levels;
    const ExactRun r = mesh_exact(io::read_surface((dir / c.name).string()), 0, p);
    expect_sound(r);
    EXPECT_EQ(r.st.retry.kept, r.st.retry.tried) << c.name;  // anchor's retry: kept
    EXPECT_EQ(r.st.retry.tried, std::string(c.name) == "anchor.off" && run.retry_levels > 0)
        << c.name;
    EXPECT_EQ(r.contract.triangles_off_group, 0u) << c.name << ": " << r.contract.first_problem;
    if (std::string(c.name) == "anchor.off") {
      EXPECT_GT(r.st.chords.snaps, 0u);
    }
    const QualityReport q = quality_report(r.m);
    EXPECT_GE(q.min_angle, c.min_floor) << c.name;
    EXPECT_LE(q.max_angle, c.max_cap) << c.name;
    if (c.every_feature) {
      EXPECT_TRUE(r.contract.ok) << c.name << ": " << r.contract.first_problem;
      EXPECT_EQ(r.st.matching.curves_matched, r.st.matching.curves) << c.name;
      EXPECT_EQ(r.st.matching.corners_matched, r.st.matching.corners) << c.name;
    }
  }
}

/// elephant (corpus; skipped without ../shared; a scan, where the 30-degree feature angle finds
/// 934 corners and 831 curves, many closer than a cell): without the release its band reaches
/// [8.06, 170.97]; the release (feature_release.h, FeatureMatchParams::release_rounds) frees a
/// vertex of each tet outside the preset's proven range that has one on a corner or curve, and
/// optimises around it again: measured [11.32, 158.41], 8 corners and 14 curves released in 2
/// rounds. Both sides of the trade are asserted: with it every tet is within the proven range
/// and the released features are ones the validator finds missing; without it a tet is outside
/// the range and nothing is released.
TEST(ExactBoundary, features_are_released_where_tets_leave_the_proven_range) {
  const std::filesystem::path file = std::filesystem::path(treemesh::testing::shared_dir()) /
                                     "corpus" / "surfaces" / "elephant.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no corpus file " << file;
  const auto& pre = Mesh3dParams{}.stuffing.preset;
  Mesh3dParams keep;
  keep.matching.release_rounds = 0;
  const ExactRun kept = mesh_exact(io::read_surface(file.string()), 0, keep);
  expect_sound(kept);
  EXPECT_EQ(kept.st.release.rounds, 0u);
  EXPECT_LT(quality_report(kept.m).min_angle, pre.min_dihedral);

  const ExactRun r = mesh_exact(io::read_surface(file.string()));
  expect_sound(r);
  const QualityReport q = quality_report(r.m);
  EXPECT_GE(q.min_angle, pre.min_dihedral);
  EXPECT_LE(q.max_angle, pre.max_dihedral);
  EXPECT_GE(r.st.release.rounds, 1u);
  EXPECT_GE(r.st.release.corners + r.st.release.curves, 1u);
  EXPECT_EQ(r.st.matching.corners_matched + r.st.release.corners, kept.st.matching.corners_matched);
  EXPECT_EQ(r.st.matching.curves_matched + r.st.release.curves, kept.st.matching.curves_matched);
  EXPECT_EQ(r.contract.corners_missing, r.st.matching.corners - r.st.matching.corners_matched);
  EXPECT_EQ(r.contract.curves_broken, r.st.matching.curves - r.st.matching.curves_matched)
      << r.contract.first_problem;
  // Each released corner and curve is a problem of its own (the list keeps the first 100).
  EXPECT_EQ(r.st.matching.problem_count,
            kept.st.matching.problem_count + r.st.release.corners + r.st.release.curves);
}

}  // namespace
}  // namespace treemesh::mesh
