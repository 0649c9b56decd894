// manifold_repair.h and tet_boundary.h on hand-made tet meshes: a bowtie (two tets sharing only
// an edge) loses its smaller fan; a mesh that is already manifold is left unchanged.
#include <gtest/gtest.h>

#include "treemesh/check/conformity.h"
#include "treemesh/mesh3d/manifold_repair.h"
#include "treemesh/geometry/tet_boundary.h"

namespace treemesh::mesh {
namespace {

TetMesh bowtie() {
  TetMesh m;
  // Edge a = 0, b = 1 on the z axis; fan 1: one small tet at +x/+y, fan 2: two tets at -x
  // (sharing the face 0-1-5), larger.
  m.vertices = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-2, 0, 0}, {-1, -2, 0}, {-1, 2, 0}};
  m.cells = {{0, 2, 3, 1}, {0, 5, 4, 1}, {0, 4, 6, 1}};
  for (auto& c : m.cells)
    if (volume6(m, c) < 0) std::swap(c[2], c[3]);
  m.cell_region = {0, 0, 0};
  compute_tet_boundary(m);
  return m;
}

TEST(TetBoundary, faces_of_one_tet_outward) {
  TetMesh m = bowtie();
  EXPECT_EQ(m.boundary.size(), 10u);  // 4 + 4 + 4 - 2 (the shared face 0-1-4)
  for (std::size_t k = 0; k < m.boundary.size(); ++k) {
    // Outward: the face's normal points away from the fourth vertex of its tet.
    const auto& f = m.boundary[k];
    bool found = false;
    for (const auto& c : m.cells) {
      int shared = 0, other = -1;
      for (auto v : c) {
        if (v == f[0] || v == f[1] || v == f[2]) ++shared;
        else other = int(v);
      }
      if (shared != 3) continue;
      found = true;
      EXPECT_LT(volume6(m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]], m.vertices[other]), 0);
    }
    EXPECT_TRUE(found);
  }
}

TEST(ManifoldRepair, a_bowtie_keeps_its_larger_fan) {
  TetMesh m = bowtie();
  ManifoldRepairStats st;
  ASSERT_TRUE(repair_non_manifold_edges(m, &st));
  EXPECT_EQ(st.non_manifold_edges, 1u);
  EXPECT_EQ(st.removed_tets, 1u);
  EXPECT_NEAR(st.removed_volume, 1.0 / 6, 1e-12);
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 5u);  // vertices 2 and 3 are gone
  EXPECT_EQ(m.boundary.size(), 6u);
  const auto conf = is_conforming(m);
  EXPECT_TRUE(conf.ok) << conf.message;
}

TEST(ManifoldRepair, a_manifold_mesh_is_unchanged) {
  TetMesh m = bowtie();
  m.cells.erase(m.cells.begin());
  m.cell_region.pop_back();
  compact_vertices(m);
  compute_tet_boundary(m);
  const TetMesh before = m;
  ManifoldRepairStats st;
  ASSERT_TRUE(repair_non_manifold_edges(m, &st));
  EXPECT_EQ(st.removed_tets, 0u);
  EXPECT_EQ(st.passes, 0);
  EXPECT_EQ(m.cells.size(), before.cells.size());
  EXPECT_EQ(m.boundary, before.boundary);
}

}  // namespace
}  // namespace treemesh::mesh
