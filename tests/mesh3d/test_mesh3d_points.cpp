// 3D point sets: the band refinement's point and size rules (band_refine.h), the enlarged box
// domain and mesh_points (mesh3d_points.h), and points as vertices (point_vertices.h): every
// point a vertex, the template tets and the boundary unchanged, the volume kept, conformity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "support/point_sets.h"
#include "treemesh/core/error.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/peers/tetgen_peer.h"
#include "treemesh/check/conformity.h"
#include "treemesh/mesh3d/mesh3d_points.h"
#include "treemesh/check/quality.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::mesh {
namespace {

using Tri = std::array<Vec<3>, 3>;
using Tet = std::array<Vec<3>, 4>;

double mesh_volume(const TetMesh& m) {
  double v = 0;
  for (const auto& c : m.cells) v += volume6(m, c) / 6;
  return v;
}

/// Boundary triangles as sorted coordinate triples (independent of vertex numbering).
std::multiset<Tri> boundary_geometry(const TetMesh& m) {
  std::multiset<Tri> s;
  for (const auto& f : m.boundary) {
    Tri t{m.vertices[f[0]], m.vertices[f[1]], m.vertices[f[2]]};
    std::sort(t.begin(), t.end());
    s.insert(t);
  }
  return s;
}

Tet tet_geometry(const TetMesh& m, const TetMesh::Cell& c) {
  Tet t{m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]};
  std::sort(t.begin(), t.end());
  return t;
}

void expect_valid(const TetMesh& m) {
  const auto conf = is_conforming(m);
  EXPECT_TRUE(conf.ok) << conf.message;
  for (std::size_t c = 0; c < m.cells.size(); ++c) ASSERT_GT(volume6(m, m.cells[c]), 0) << c;
}

TEST(BandRefine, point_octree_rule_band_rule_and_size_function) {
  const auto pts = testing::clustered_points<3>(400, 4, 0.03, 7);
  const TriangleSurface box = enlarged_box_surface(pts, 0.1);
  const SurfaceIndex index(box);
  BandRefineParams p;
  p.origin = {-1, -1, -1};
  p.side = 4;
  p.depth = 7;  // finest 1/32
  p.refine_points = pts;
  const auto size = [](const Vec<3>& c) { return c[0] < 0.5 ? 0.5 : 0.25; };
  p.size_function = size;
  std::size_t splits = 0;
  const auto t = refine_band(index, p, &splits);
  EXPECT_GT(splits, 0u);
  const double hf = std::ldexp(p.side, -p.depth);
  std::size_t finest_with_two = 0;
  std::vector<tree::NodeId> leaves;
  t.for_each_leaf([&](tree::NodeId n) { leaves.push_back(n); });
  for (const auto n : leaves) {
    const Box<3> b = t.cell(n);
    const double h = b.hi[0] - b.lo[0];
    std::size_t inside = 0;
    for (const auto& q : pts) inside += b.contains(q);
    Box<3> g = b;
    for (int a = 0; a < 3; ++a) g.lo[a] -= 2 * hf, g.hi[a] += 2 * hf;
    Vec<3> c;
    for (int a = 0; a < 3; ++a) c[a] = 0.5 * (b.lo[a] + b.hi[a]);
    if (t.node(n).level < p.depth) {
      // Random points lie on no split plane, so the closed-box count is the leaf's count.
      EXPECT_LE(inside, 1u) << "leaf at level " << int(t.node(n).level);
      EXPECT_FALSE(index.meets(g)) << "a band leaf above the finest level";
      if (index.side(c) > 0) {
        EXPECT_LE(h, size(c));
      }
    } else if (inside >= 2) {
      ++finest_with_two;
    }
  }
  EXPECT_GT(finest_with_two, 0u);  // clusters denser than the finest cell: the depth limit holds
}

TEST(Mesh3dPoints, enlarged_box_is_closed_snapped_and_contains_the_points) {
  const auto pts = testing::uniform_points<3>(50, 3, -2.0, 3.0);
  const TriangleSurface s = enlarged_box_surface(pts, 0.1);
  EXPECT_NO_THROW(check_closed_surface(s));
  ASSERT_EQ(s.triangles.size(), 12u);
  EXPECT_EQ(std::set<int>(s.triangle_tag.begin(), s.triangle_tag.end()).size(), 6u);
  Box<3> b{s.vertices[0], s.vertices[0]};
  for (const auto& v : s.vertices)
    for (int a = 0; a < 3; ++a)
      b.lo[a] = std::min(b.lo[a], v[a]), b.hi[a] = std::max(b.hi[a], v[a]);
  Box<3> pb{pts[0], pts[0]};
  for (const auto& q : pts)
    for (int a = 0; a < 3; ++a)
      pb.lo[a] = std::min(pb.lo[a], q[a]), pb.hi[a] = std::max(pb.hi[a], q[a]);
  double e = 0, pe = 0;
  for (int a = 0; a < 3; ++a)
    e = std::max(e, b.hi[a] - b.lo[a]), pe = std::max(pe, pb.hi[a] - pb.lo[a]);
  const double h = finest_side_for(e / kDefaultCellsAcross);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(b.lo[a], pb.lo[a] - 0.1 * pe);
    EXPECT_GE(b.hi[a], pb.hi[a] + 0.1 * pe);
    EXPECT_EQ(std::fmod(b.lo[a], h), 0.0);
    EXPECT_EQ(std::fmod(b.hi[a], h), 0.0);
  }
  // Outward: the divergence-theorem volume is the box's.
  double vol = 0;
  for (const auto& t : s.triangles) {
    const auto &p = s.vertices[t[0]], &q = s.vertices[t[1]], &r = s.vertices[t[2]];
    vol += volume6({0, 0, 0}, p, q, r) / 6;
  }
  EXPECT_NEAR(vol, (b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]), 1e-9 * vol);
  EXPECT_THROW(enlarged_box_surface({}, 0.1), InputError);
  EXPECT_THROW(enlarged_box_surface({{0, 0, std::nan("")}}, 0.1), InputError);
  EXPECT_THROW(enlarged_box_surface(pts, 0), ParameterError);
  EXPECT_NO_THROW(enlarged_box_surface({{1, 2, 3}}, 0.1));  // a single point: a unit box
}

TEST(Mesh3dPoints, the_box_is_meshed_exactly_and_graded_around_the_points) {
  const auto pts = testing::clustered_points<3>(300, 3, 0.02, 11);
  const TriangleSurface box = enlarged_box_surface(pts, 0.2);
  PointMesh3dParams p;
  PointMesh3dStats st;
  const TetMesh m = mesh_points(pts, &box, p, &st);
  expect_valid(m);
  EXPECT_GT(st.mesh.point_splits, 0u);
  double box_vol = 0;
  for (const auto& t : box.triangles)
    box_vol += volume6({0, 0, 0}, box.vertices[t[0]], box.vertices[t[1]], box.vertices[t[2]]) / 6;
  EXPECT_NEAR(mesh_volume(m), box_vol, 1e-9 * box_vol);  // the sides lie on lattice planes
  const auto q = quality_report(m);
  EXPECT_GE(q.min_angle, stuffing::kMinDihedralSafe.min_dihedral);
  EXPECT_LE(q.max_angle, stuffing::kMinDihedralSafe.max_dihedral);
  EXPECT_EQ(std::set<int>(m.boundary_marker.begin(), m.boundary_marker.end()).size(), 6u);
  // Graded: more tets than without the points.
  Mesh3dStats plain;
  const TetMesh without = mesh_surface(box, {}, &plain);
  EXPECT_GT(m.cells.size(), without.cells.size());
  EXPECT_GT(st.mesh.leaves, plain.leaves);
}

struct Inserted {
  TetMesh before, after;
  PointVertexStats st;
};

/// Meshes the domain around pts (finest side `coarser` times the default: quicker, the box's
/// sides then cut the lattice), then inserts the points into a copy.
Inserted insert(const std::vector<Vec<3>>& pts, const TriangleSurface& domain, double coarser,
                PointVertexParams vp = {}) {
  if (!vp.cavity_mesher) vp.cavity_mesher = peers::tetgen_cavity_mesher();
  Inserted r;
  PointMesh3dParams p;
  if (coarser > 1) {
    double e = 0;
    for (int a = 0; a < 3; ++a) e = std::max(e, domain.vertices[7][a] - domain.vertices[0][a]);
    p.mesh.min_size = coarser * e / kDefaultCellsAcross;
  }
  r.before = mesh_points(pts, &domain, p);
  r.after = r.before;
  insert_points_as_vertices(r.after, pts, vp, &r.st);
  return r;
}

TEST(PointVertices, every_point_becomes_a_vertex_and_the_rest_is_kept) {
  auto pts = testing::uniform_points<3>(120, 5, 0.0, 1.0);
  const TriangleSurface box = enlarged_box_surface(pts, 0.1);
  pts.push_back(pts[3]);           // a duplicate
  pts.push_back({5.0, 0.5, 0.5});  // outside the box
  const Inserted r = insert(pts, box, 3);
  expect_valid(r.after);
  EXPECT_EQ(r.st.points, 122u);
  EXPECT_EQ(r.st.duplicates, 1u);
  EXPECT_EQ(r.st.outside, 1u);
  EXPECT_EQ(r.st.inserted, 120u);
  EXPECT_GT(r.st.strip_tets, 0u);
  const std::set<Vec<3>> vertices(r.after.vertices.begin(), r.after.vertices.end());
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) EXPECT_TRUE(vertices.count(pts[i])) << i;
  EXPECT_EQ(boundary_geometry(r.after), boundary_geometry(r.before));
  EXPECT_EQ(r.after.boundary_marker.size(), r.after.boundary.size());
  EXPECT_NEAR(mesh_volume(r.after), mesh_volume(r.before), 1e-9 * mesh_volume(r.before));
  // The template tets (all but the last strip_tets) are tets of the template mesh.
  std::set<Tet> old;
  for (const auto& c : r.before.cells) old.insert(tet_geometry(r.before, c));
  const std::size_t n_template = r.after.cells.size() - r.st.strip_tets;
  EXPECT_EQ(n_template + r.st.cavity_tets, r.before.cells.size());
  for (std::size_t c = 0; c < n_template; ++c)
    ASSERT_TRUE(old.count(tet_geometry(r.after, r.after.cells[c]))) << c;
  // The points are vertices of cavity tets only.
  const std::set<Vec<3>> given(pts.begin(), pts.end());
  for (std::size_t c = 0; c < n_template; ++c)
    for (auto v : r.after.cells[c]) ASSERT_FALSE(given.count(r.after.vertices[v])) << c;
}

TEST(PointVertices, smoothing_moves_only_the_cavity_steiner_vertices) {
  const auto pts = testing::uniform_points<3>(60, 21, 0.0, 1.0);
  const TriangleSurface box = enlarged_box_surface(pts, 0.1);
  PointMesh3dParams p;
  p.points_as_vertices = true;
  p.vertices.cavity_mesher = peers::tetgen_cavity_mesher();
  double e = 0;
  for (int a = 0; a < 3; ++a) e = std::max(e, box.vertices[7][a] - box.vertices[0][a]);
  p.mesh.min_size = 2 * e / kDefaultCellsAcross;
  PointMesh3dStats plain_st, st;
  const TetMesh plain = mesh_points(pts, &box, p, &plain_st);
  p.mesh.smooth = true;
  const TetMesh m = mesh_points(pts, &box, p, &st);
  expect_valid(m);
  ASSERT_EQ(m.cells, plain.cells);
  const std::size_t n_template = m.cells.size() - st.vertices.strip_tets;
  std::vector<char> template_vertex(m.vertices.size(), 0);
  for (std::size_t c = 0; c < n_template; ++c)
    for (auto v : m.cells[c]) template_vertex[v] = 1;
  const std::set<Vec<3>> given(pts.begin(), pts.end());
  std::size_t moved = 0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (template_vertex[v] || given.count(plain.vertices[v])) {
      EXPECT_EQ(m.vertices[v], plain.vertices[v]) << v;
    }
    moved += m.vertices[v] != plain.vertices[v];
  }
  EXPECT_GT(moved, 0u);
  EXPECT_GE(st.mesh.smooth.min_dihedral_after, st.mesh.smooth.min_dihedral_before);
  EXPECT_LE(st.mesh.smooth.max_dihedral_after, st.mesh.smooth.max_dihedral_before);
}

TEST(PointVertices, separate_clusters_give_separate_cavities_and_boundary_points_are_skipped) {
  std::vector<Vec<3>> pts{{0.1, 0.1, 0.1},   {0.12, 0.11, 0.1}, {0.9, 0.9, 0.9},
                          {0.88, 0.9, 0.91}, {0.0, 0.5, 0.5},   {1.0, 1.0, 0.0}};
  TriangleSurface box = enlarged_box_surface(pts, 0.1);
  // A point exactly on the box's xmin side.
  pts.push_back({box.vertices[0][0], 0.5, 0.5});
  const Inserted r = insert(pts, box, 1);
  expect_valid(r.after);
  EXPECT_EQ(r.st.outside, 1u);
  EXPECT_EQ(r.st.inserted, 6u);
  EXPECT_GE(r.st.cavity_components, 2u);
  EXPECT_EQ(boundary_geometry(r.after), boundary_geometry(r.before));
}

TEST(PointVertices, inside_a_surface_domain_and_bad_parameters) {
  // Points in a unit box, domain = a smaller box: the points outside it are skipped.
  const auto pts = testing::uniform_points<3>(200, 9, 0.0, 1.0);
  const TriangleSurface domain = enlarged_box_surface({{0.3, 0.3, 0.3}, {0.7, 0.7, 0.7}}, 0.01);
  const Inserted r = insert(pts, domain, 3);
  expect_valid(r.after);
  EXPECT_GT(r.st.outside, 0u);
  EXPECT_GT(r.st.inserted, 0u);
  EXPECT_EQ(r.st.outside + r.st.inserted, 200u);
  TetMesh m = r.before;
  EXPECT_THROW(insert_points_as_vertices(m, pts, {.cavity_factor = 0.2}), ParameterError);
  EXPECT_THROW(peers::tetgen_cavity_mesher("p;q"), ParameterError);
  EXPECT_THROW(insert_points_as_vertices(m, pts, {}), ParameterError);  // no cavity mesher
}

}  // namespace
}  // namespace treemesh::mesh
