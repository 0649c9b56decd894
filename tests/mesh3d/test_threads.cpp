// The same mesh for every thread count (issue 12): mesh_surface with threads 1, 2, 3 and 8 (more
// than the cores) gives the same arrays, bit for bit, on a graded torus, the exact-boundary duct
// and a torus meshed with the smoothing pass; the quality report and the fidelity likewise.
#include <gtest/gtest.h>

#include <string>

#include "support/paths.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/core/error.h"
#include "treemesh/core/threads.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_check.h"

namespace {

using namespace treemesh;
using namespace treemesh::mesh;

std::string bundled(const std::string& name) {
  return std::string(treemesh::testing::source_dir()) + "/meshes/" + name;
}

struct Run {
  TetMesh m;
  Mesh3dStats st;
};

Run mesh_with(const TriangleSurface& s, Mesh3dParams p, int threads) {
  p.threads = threads;
  Run r;
  r.m = mesh_surface(s, p, &r.st);
  return r;
}

void expect_same(const Run& a, const Run& b, int threads) {
  SCOPED_TRACE(std::to_string(threads) + " threads against 1");
  ASSERT_EQ(a.m.vertices.size(), b.m.vertices.size());
  ASSERT_EQ(a.m.cells.size(), b.m.cells.size());
  // Exact equality of every coordinate and index (no tolerance).
  EXPECT_TRUE(a.m.vertices == b.m.vertices);
  EXPECT_TRUE(a.m.cells == b.m.cells);
  EXPECT_TRUE(a.m.cell_region == b.m.cell_region);
  EXPECT_TRUE(a.m.boundary == b.m.boundary);
  EXPECT_TRUE(a.m.boundary_marker == b.m.boundary_marker);
  EXPECT_EQ(a.st.lattice_vertices, b.st.lattice_vertices);
  EXPECT_EQ(a.st.lattice_tets, b.st.lattice_tets);
  EXPECT_EQ(a.st.stuffing.cut_points, b.st.stuffing.cut_points);
  EXPECT_EQ(a.st.stuffing.warped, b.st.stuffing.warped);
  EXPECT_EQ(a.st.stuffing.inside, b.st.stuffing.inside);
  EXPECT_EQ(a.st.stuffing.stencil_tets, b.st.stuffing.stencil_tets);
}

void expect_same_for_every_count(const TriangleSurface& s, const Mesh3dParams& p,
                                 std::size_t min_lattice_tets) {
  const Run one = mesh_with(s, p, 1);
  // Enough work for many chunks in every parallel stage (lattice: 2048 leaves a chunk,
  // stencils: 8192 lattice tets), so that a wrong concatenation order would show.
  ASSERT_GT(one.st.lattice_tets, min_lattice_tets);
  for (int threads : {2, 3, 8}) expect_same(one, mesh_with(s, p, threads), threads);
}

TEST(Threads, GradedTorusIsTheSameForEveryThreadCount) {
  TriangleSurface s = io::read_surface(bundled("torus.off"));
  check_closed_surface(s);
  Mesh3dParams p;
  p.min_size = 0.0625;
  expect_same_for_every_count(s, p, 100000);
}

TEST(Threads, ExactBoundaryDuctIsTheSameForEveryThreadCount) {
  TriangleSurface s = io::read_surface(bundled("duct.obj"));
  check_closed_surface(s);
  Mesh3dParams p;
  p.min_size = 0.0625;
  p.boundary = BoundaryMode::exact;
  expect_same_for_every_count(s, p, 50000);
}

TEST(Threads, ExactBoundaryBracketIsTheSameForEveryThreadCount) {
  // One group, curved creases: the matcher's parallel closest points, the band's smoothing
  // and flips, on the bundled part.
  TriangleSurface s = io::read_surface(bundled("bracket.off"));
  check_closed_surface(s);
  Mesh3dParams p;
  p.boundary = BoundaryMode::exact;
  expect_same_for_every_count(s, p, 50000);
}

TEST(Threads, SmoothedTorusIsTheSameForEveryThreadCount) {
  TriangleSurface s = io::read_surface(bundled("torus.off"));
  check_closed_surface(s);
  Mesh3dParams p;
  p.min_size = 0.125;
  p.smooth = true;
  expect_same_for_every_count(s, p, 20000);
}

TEST(Threads, QualityAndFidelityAreTheSameForEveryThreadCount) {
  TriangleSurface s = io::read_surface(bundled("torus.off"));
  check_closed_surface(s);
  Mesh3dParams p;
  p.min_size = 0.0625;
  const TetMesh m = mesh_surface(s, p);
  QualityReport q1;
  SurfaceDistance d1;
  with_threads(1, [&] {
    q1 = quality_report(m);
    d1 = boundary_distance(m, s, 1);
  });
  for (int threads : {2, 3, 8}) {
    QualityReport q;
    SurfaceDistance d;
    with_threads(threads, [&] {
      q = quality_report(m);
      d = boundary_distance(m, s, 1);
    });
    // The sums are taken in cell order: the means are equal, not just close.
    EXPECT_EQ(q.mean_min_angle, q1.mean_min_angle);
    EXPECT_EQ(q.mean_radius_ratio, q1.mean_radius_ratio);
    EXPECT_EQ(q.min_angle, q1.min_angle);
    EXPECT_EQ(q.worst_cell, q1.worst_cell);
    EXPECT_EQ(q.max_angle, q1.max_angle);
    EXPECT_TRUE(q.min_angle_histogram.counts == q1.min_angle_histogram.counts);
    EXPECT_EQ(d.mesh_to_input, d1.mesh_to_input);
    EXPECT_EQ(d.input_to_mesh, d1.input_to_mesh);
    EXPECT_EQ(d.mean_mesh_to_input, d1.mean_mesh_to_input);
    EXPECT_EQ(d.samples, d1.samples);
  }
}

TEST(Threads, NegativeThreadCountIsAParameterError) {
  TriangleSurface s = io::read_surface(bundled("torus.off"));
  Mesh3dParams p;
  p.threads = -1;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
}

}  // namespace
