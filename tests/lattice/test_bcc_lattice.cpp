// The graded BCC lattice (lattice/bcc_lattice.h): on uniform and random face+edge balanced
// octrees the uncut lattice must be conforming (the independent is_conforming, closed boundary
// included), fill the root cube exactly, and have every dihedral angle in [45, 120] degrees to
// 1e-9; uniform interior tets are the BCC tet (60 and 90 only); unbalanced trees are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "support/point_sets.h"
#include "treemesh/core/error.h"
#include "treemesh/lattice/bcc_lattice.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/validate.h"

namespace treemesh::lattice {
namespace {

using tree::Octree;

double volume(const BccLattice& l) {
  double v = 0;
  for (const auto& t : l.tets) {
    const auto& a = l.vertices[t[0]];
    const auto& b = l.vertices[t[1]];
    const auto& c = l.vertices[t[2]];
    const auto& d = l.vertices[t[3]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
    v += (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)) / 6;
  }
  return v;
}

/// Every property that holds for any face+edge balanced octree.
void check_lattice(const Octree& t) {
  ASSERT_TRUE(tree::is_balanced(t, tree::BalanceKind::face_edge).ok);
  const BccLattice l = graded_bcc_lattice(t);
  ASSERT_EQ(l.tet_kind.size(), l.tets.size());
  ASSERT_EQ(l.vertex_kind.size(), l.vertices.size());
  const auto conf = mesh::is_conforming(l.as_mesh());
  EXPECT_TRUE(conf.ok) << conf.message;
  const double side = t.side();
  EXPECT_NEAR(volume(l), side * side * side, 1e-12 * side * side * side);
  std::map<TetKind, std::pair<double, double>> range;
  for (std::size_t k = 0; k < l.tets.size(); ++k) {
    const auto& tt = l.tets[k];
    const auto ang = mesh::dihedral_angles(l.vertices[tt[0]], l.vertices[tt[1]], l.vertices[tt[2]],
                                           l.vertices[tt[3]]);
    const double lo = *std::min_element(ang.begin(), ang.end());
    const double hi = *std::max_element(ang.begin(), ang.end());
    auto& r = range.try_emplace(l.tet_kind[k], 180.0, 0.0).first->second;
    r.first = std::min(r.first, lo);
    r.second = std::max(r.second, hi);
    ASSERT_GE(lo, 45 - 1e-9) << "tet " << k << " kind " << int(l.tet_kind[k]);
    ASSERT_LE(hi, 120 + 1e-9) << "tet " << k << " kind " << int(l.tet_kind[k]);
  }
  // Per template, the documented ranges.
  if (range.count(TetKind::bcc)) {
    EXPECT_NEAR(range[TetKind::bcc].first, 60, 1e-9);
    EXPECT_NEAR(range[TetKind::bcc].second, 90, 1e-9);
  }
  for (TetKind k : {TetKind::bisected, TetKind::quadrisected, TetKind::boundary_fan})
    if (range.count(k)) {
      EXPECT_GE(range[k].first, 45 - 1e-9);
      EXPECT_LE(range[k].second, 90 + 1e-9);
    }
}

TEST(BccLattice, uniform_octree_is_the_bcc_lattice) {
  // A uniform tree of depth 3: grid points at the cell centres, one per leaf.
  std::vector<Vec<3>> pts;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) pts.push_back({(i + 0.5) / 8, (j + 0.5) / 8, (k + 0.5) / 8});
  pts.push_back({0, 0, 0});
  pts.push_back({1, 1, 1});
  auto t = Octree::build(pts, {.capacity = 2, .max_depth = 3});
  tree::balance(t, {.kind = tree::BalanceKind::face_edge});
  check_lattice(t);
  const BccLattice l = graded_bcc_lattice(t);
  std::size_t bcc = 0, half = 0;
  for (auto k : l.tet_kind) {
    bcc += k == TetKind::bcc;
    half += k == TetKind::half_pyramid;
  }
  // 512 cells: 3 * 8 * 8 * 7 interior faces with 4 BCC tets each; 6 * 64 boundary faces with 2.
  EXPECT_EQ(bcc, 4u * 3 * 8 * 8 * 7);
  EXPECT_EQ(half, 2u * 6 * 64);
  EXPECT_EQ(l.tets.size(), bcc + half);
}

TEST(BccLattice, random_graded_octrees) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto pts = treemesh::testing::clustered_points<3>(400, 3 + seed % 3, seed % 2 ? 1e-3 : 3e-2, seed);
    auto t = Octree::build(pts, {.capacity = 1 + seed % 3, .max_depth = 12});
    tree::balance(t, {.kind = tree::BalanceKind::face_edge});
    check_lattice(t);
  }
}

TEST(BccLattice, one_fine_corner_cell) {
  // Two points close together near a corner: a deep refinement graded out to the root.
  std::vector<Vec<3>> pts{{0.01, 0.01, 0.01}, {0.011, 0.012, 0.013}, {1, 1, 1}};
  auto t = Octree::build(pts, {.capacity = 1, .max_depth = 10});
  tree::balance(t, {.kind = tree::BalanceKind::face_edge});
  check_lattice(t);
}

TEST(BccLattice, refuses_a_tree_that_is_not_face_edge_balanced) {
  std::vector<Vec<3>> pts{{0.01, 0.01, 0.01}, {0.011, 0.012, 0.013}, {1, 1, 1}};
  auto t = Octree::build(pts, {.capacity = 1, .max_depth = 10});
  ASSERT_FALSE(tree::is_balanced(t, tree::BalanceKind::face_edge).ok);
  try {
    graded_bcc_lattice(t);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not face+edge balanced"), std::string::npos) << e.what();
  }
  // Face balance alone is not enough either (an edge neighbour two levels finer).
  tree::balance(t, {.kind = tree::BalanceKind::face});
  if (!tree::is_balanced(t, tree::BalanceKind::face_edge).ok) {
    EXPECT_THROW(graded_bcc_lattice(t), InputError);
  }
}

}  // namespace
}  // namespace treemesh::lattice
