// Resource limits of the 3D mesher (mesh3d/mesh_limits.h): the estimate made after balancing is
// close to the mesh that follows, a limit below it refuses before the lattice is built (naming
// the limit and the estimate), a limit above it changes nothing, and a cell size far too small
// for the memory limit stops the band refinement early instead of running without end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/paths.h"
#include "support/solids.h"
#include "treemesh/core/error.h"
#include "treemesh/core/machine.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/mesh3d/mesh_limits.h"

namespace treemesh::mesh {
namespace {

TriangleSurface torus() {
  return io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/torus.off");
}

struct Case {
  const char* name;
  TriangleSurface s;
  double min_size;
};

std::vector<Case> cases() {
  return {{"torus coarse", torus(), 0.1},
          {"torus fine", torus(), 0.03},
          {"cylinder", treemesh::testing::faceted_cylinder(24), 0.05}};
}

TEST(MeshLimits, EstimateAfterBalanceIsCloseToTheMesh) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    Mesh3dParams p;
    p.min_size = c.min_size;
    Mesh3dStats st;
    const TetMesh m = mesh_surface(c.s, p, &st);
    EXPECT_EQ(st.estimate.leaves, st.leaves);
    EXPECT_NEAR(st.estimate.lattice_tets, double(st.lattice_tets), 0.05 * st.lattice_tets);
    EXPECT_NEAR(st.estimate.tets, double(m.cells.size()), 0.25 * m.cells.size());
    EXPECT_GT(st.estimate.peak_bytes, kBaseBytes);
  }
}

TEST(MeshLimits, TetLimitBelowTheEstimateRefusesBeforeTheLattice) {
  const auto s = torus();
  Mesh3dParams p;
  p.min_size = 0.05;
  Mesh3dStats st;
  const std::size_t tets = mesh_surface(s, p, &st).cells.size();
  std::vector<std::string> stages;
  p.progress = [&](const ProgressEvent& e) {
    if (stages.empty() || stages.back() != e.stage) stages.emplace_back(e.stage);
  };
  p.limits.max_tets = tets / 2;
  try {
    mesh_surface(s, p);
    FAIL() << "no LimitError";
  } catch (const LimitError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_tets = " + std::to_string(tets / 2)), std::string::npos) << what;
    EXPECT_NE(what.find("would have about"), std::string::npos) << what;
  }
  EXPECT_EQ(std::count(stages.begin(), stages.end(), "lattice"), 0) << "refused too late";
  EXPECT_GE(std::count(stages.begin(), stages.end(), "balance"), 1);
  // A limit above the count changes nothing.
  p.limits.max_tets = 2 * tets;
  p.progress = {};
  EXPECT_EQ(mesh_surface(s, p).cells.size(), tets);
}

/// The torus at min_size 0.05 without limits: its parameters, stats and tet count.
struct Baseline {
  TriangleSurface s = torus();
  Mesh3dParams p{.min_size = 0.05};
  Mesh3dStats st;
  std::size_t tets = mesh_surface(s, p, &st).cells.size();
};

TEST(MeshLimits, TetLimitBetweenEstimateAndCountRefusesAfterStuffing) {
  auto [s, p, st, tets] = Baseline();
  // Whichever side of the count the estimate lies, one tet fewer than the count is refused.
  p.limits.max_tets = tets - 1;
  EXPECT_THROW(mesh_surface(s, p), LimitError);
  p.limits.max_tets = tets;
  EXPECT_EQ(mesh_surface(s, p).cells.size(), tets);
}

TEST(MeshLimits, MemoryLimitBelowTheEstimateRefuses) {
  auto [s, p, st, tets] = Baseline();
  p.limits.max_memory = static_cast<std::size_t>(st.estimate.peak_bytes / 2);
  try {
    mesh_surface(s, p);
    FAIL() << "no LimitError";
  } catch (const LimitError& e) {
    EXPECT_NE(std::string(e.what()).find("max_memory"), std::string::npos) << e.what();
  }
  p.limits.max_memory = static_cast<std::size_t>(st.estimate.peak_bytes * 2);
  EXPECT_NO_THROW(mesh_surface(s, p));
}

TEST(MeshLimits, TinyCellSizeStopsTheRefinementAtTheMemoryLimit) {
  // min_size 1e-5 on a torus 2 units across: about 1e11 band leaves. With 64 MB the refinement
  // must stop within a few thousand leaves of its cap.
  Mesh3dParams p;
  p.min_size = 1e-5;
  p.limits.max_memory = 64u << 20;
  std::size_t leaves_seen = 0;
  p.progress = [&](const ProgressEvent& e) {
    if (e.stage == "tree") leaves_seen = std::max<std::size_t>(leaves_seen, e.done);
  };
  const std::size_t cap = refinement_leaf_cap(p.limits, torus().triangles.size());
  EXPECT_GT(cap, 1000u);
  try {
    mesh_surface(torus(), p);
    FAIL() << "no LimitError";
  } catch (const LimitError& e) {
    EXPECT_NE(std::string(e.what()).find("octree refinement passed " + std::to_string(cap)),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("max_memory = 67 MB"), std::string::npos) << e.what();
  }
  EXPECT_LE(leaves_seen, cap + 8 * 4096);
}

TEST(MeshLimits, DefaultMemoryLimitIsAFractionOfTheMachine) {
  const std::size_t phys = physical_memory_bytes();
  ASSERT_GT(phys, 0u);
  EXPECT_EQ(memory_limit({}), static_cast<std::size_t>(kDefaultMemoryFraction * double(phys)));
  EXPECT_EQ(memory_limit({.max_memory = 12345}), 12345u);
}

}  // namespace
}  // namespace treemesh::mesh
