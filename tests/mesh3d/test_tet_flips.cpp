// 2-3 flips and edge removal (mesh3d/tet_flips.h): the textbook configurations flip the way
// they must, and on a stuffed mesh made worse by random interior moves the flips keep the mesh
// conforming, positively oriented and of the same volume, leave vertices, boundary triangles and
// markers alone, never lower the worst quality of what they touch, and mend bad tets.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "support/paths.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/mesh3d/sub_mesh.h"
#include "treemesh/mesh3d/tet_flips.h"

namespace treemesh::mesh {
namespace {

double volume(const TetMesh& m, const TetMesh::Cell& c) {
  const auto& a = m.vertices[c[0]];
  Vec<3> u, v, w;
  for (int k = 0; k < 3; ++k)
    u[k] = m.vertices[c[1]][k] - a[k], v[k] = m.vertices[c[2]][k] - a[k],
    w[k] = m.vertices[c[3]][k] - a[k];
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6;
}

double worst_quality(const TetMesh& m, double lo = 18, double hi = 150) {
  double q = 1e300;
  for (const auto& c : m.cells) {
    const auto d =
        dihedral_angles(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]);
    const auto [a, b] = std::minmax_element(d.begin(), d.end());
    q = std::min(q, std::min(*a / lo, (180 - *b) / (180 - hi)));
  }
  return q;
}

/// Every tet of `after` positive, and the volumes of before and after equal.
void expect_same_union(const TetMesh& before, const TetMesh& after) {
  double v0 = 0, v1 = 0;
  for (const auto& c : before.cells) v0 += volume(before, c);
  for (const auto& c : after.cells) {
    EXPECT_GT(volume(after, c), 0);
    v1 += volume(after, c);
  }
  EXPECT_NEAR(v0, v1, 1e-12 * v0);
}

/// flip_tets(from) gives the cells of `to`.
void expect_flips_to(const TetMesh& from, const TetMesh& to, const TetFlipParams& p = {}) {
  TetMesh again = from;
  flip_tets(again, p);
  EXPECT_EQ(again.cells, to.cells);
}

/// What every flip keeps: a conforming mesh of the same union, the vertices, the boundary
/// markers (as a multiset) and the worst quality (not lower).
void expect_sound_flips(const TetMesh& before, const TetMesh& after) {
  const auto v = is_conforming(after);
  EXPECT_TRUE(v.ok) << v.message;
  EXPECT_EQ(after.vertices, before.vertices);
  EXPECT_EQ(after.cell_region.size(), after.cells.size());
  std::multiset<int> m0(before.boundary_marker.begin(), before.boundary_marker.end()),
      m1(after.boundary_marker.begin(), after.boundary_marker.end());
  EXPECT_EQ(m0, m1);
  expect_same_union(before, after);
  EXPECT_GE(worst_quality(after), worst_quality(before));
}

TetMesh from_cells(std::vector<Vec<3>> v, std::vector<TetMesh::Cell> cells) {
  TetMesh m;
  m.vertices = std::move(v);
  for (auto& c : cells) {
    m.cells.push_back(c);
    if (volume(m, c) < 0) std::swap(m.cells.back()[0], m.cells.back()[1]);
  }
  m.cell_region.assign(m.cells.size(), 0);
  return m;
}

TEST(TetFlips, three_tets_around_an_edge_become_two) {
  // The edge ab crosses the triangle pqr close to pq: the tet (p, q, a, b) is flat (6.7 / 170.5
  // degrees); (p, q, r, a) and (p, q, r, b) have 50.8 / 96.7.
  const TetMesh m0 =
      from_cells({{0, 0, 0}, {1.2, 0, 0}, {0.6, 1, 0}, {0.6, 0.05, 0.6}, {0.6, 0.05, -0.6}},
                 {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}});
  TetMesh m = m0;
  TetFlipStats st;
  flip_tets(m, {}, &st);
  EXPECT_EQ(st.edge_removals, 1u);
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_GT(worst_quality(m), worst_quality(m0));
  expect_same_union(m0, m);
}

TEST(TetFlips, a_cap_and_its_neighbour_across_a_face_become_three) {
  // d sits 0.06 above the centre of the unit triangle abc: the cap (a, b, c, d) has 11.7 / 159.7
  // degrees; with e 0.7 below, the three tets around de have 36.8 / 120.
  const double gx = 0.5, gy = 0.8660254037844386 / 3;
  const TetMesh m0 = from_cells(
      {{0, 0, 0}, {1, 0, 0}, {0.5, 0.8660254037844386, 0}, {gx, gy, 0.06}, {gx, gy, -0.7}},
      {{0, 1, 2, 3}, {0, 2, 1, 4}});
  TetMesh m = m0;
  TetFlipStats st;
  flip_tets(m, {}, &st);
  EXPECT_EQ(st.flips23, 1u);
  ASSERT_EQ(m.cells.size(), 3u);
  EXPECT_NEAR(worst_quality(m), (180 - 120.0) / (180 - 150), 0.01);  // set by the 120 degrees
  expect_same_union(m0, m);
  // Done: the three good tets do not flip back.
  expect_flips_to(m, m);
}

/// The boundary facets of m's tets (faces of one tet), outward, with `marker` of a face in the
/// plane z = 0 set to 1 and the others 2.
void set_boundary(TetMesh& m) {
  std::map<std::array<std::uint32_t, 3>, std::pair<int, std::array<std::uint32_t, 3>>> faces;
  for (const auto& c : m.cells)
    for (int k = 0; k < 4; ++k) {
      // The face opposite c[k], outward for a positive tet: (c1, c2, c3) opposite c0, etc.
      static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
      const std::array<std::uint32_t, 3> f{c[kFace[k][0]], c[kFace[k][1]], c[kFace[k][2]]};
      auto key = f;
      std::sort(key.begin(), key.end());
      auto& e = faces[key];
      ++e.first;
      e.second = f;
    }
  m.boundary.clear();
  m.boundary_marker.clear();
  for (const auto& [key, e] : faces)
    if (e.first == 1) {
      m.boundary.push_back(e.second);
      const bool flat =
          m.vertices[key[0]][2] == 0 && m.vertices[key[1]][2] == 0 && m.vertices[key[2]][2] == 0;
      m.boundary_marker.push_back(flat ? 1 : 2);
    }
}

TEST(TetFlips, a_long_diagonal_in_a_flat_face_is_flipped_and_the_face_keeps_its_marker) {
  // A pyramid over the rhombus a c b d in z = 0 split by its long diagonal ab: two flat tets.
  TetMesh m = from_cells({{0, 0, 0}, {2, 0, 0}, {1, -0.3, 0}, {1, 0.3, 0}, {1, 0, 0.5}},
                         {{0, 1, 2, 4}, {0, 1, 3, 4}});
  set_boundary(m);
  const TetMesh before = m;
  TetFlipStats st;
  flip_tets(m, {}, &st);
  EXPECT_EQ(st.boundary_edge_removals, 1u);
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_GT(worst_quality(m), worst_quality(before));
  expect_same_union(before, m);
  const auto v = is_conforming(m);
  EXPECT_TRUE(v.ok) << v.message;
  // The bottom is now split by cd, both halves marker 1, outward (normal -z); the sides stay.
  TetMesh expected = m;
  set_boundary(expected);
  std::multiset<std::pair<std::array<std::uint32_t, 3>, int>> got, want;
  for (std::size_t k = 0; k < m.boundary.size(); ++k) {
    got.insert({m.boundary[k], m.boundary_marker[k]});
    want.insert({expected.boundary[k], expected.boundary_marker[k]});
  }
  EXPECT_EQ(got.size(), 6u);
  for (const auto& [f, mk] : got) {
    if (mk != 1) continue;
    EXPECT_TRUE((std::find(f.begin(), f.end(), 2u) != f.end()) &&
                (std::find(f.begin(), f.end(), 3u) != f.end()))
        << "the new diagonal cd";
  }
  // Rotations of a triangle are the same face: compare as sets of rotated-to-min arrays.
  auto canon = [](std::array<std::uint32_t, 3> f) {
    while (f[0] != std::min({f[0], f[1], f[2]})) std::rotate(f.begin(), f.begin() + 1, f.end());
    return f;
  };
  std::multiset<std::pair<std::array<std::uint32_t, 3>, int>> g2, w2;
  for (const auto& [f, mk] : got) g2.insert({canon(f), mk});
  for (const auto& [f, mk] : want) w2.insert({canon(f), mk});
  EXPECT_EQ(g2, w2);
  // Pinned ends (a feature curve along ab) keep it.
  TetMesh kept = before;
  TetFlipParams p;
  p.pinned = {1, 1, 0, 0, 0};
  flip_tets(kept, p);
  EXPECT_EQ(kept.boundary, before.boundary);
}

TEST(TetFlips, a_long_diagonal_across_a_slight_bend_flips_only_within_boundary_bend) {
  // The pyramid above with c and d raised by 0.02: the bottom's two triangles turn by 7.6
  // degrees at ab (a convex crease), so the flip removes the sliver (a, b, c, d) from the domain.
  const TetMesh before =
      from_cells({{0, 0, 0}, {2, 0, 0}, {1, -0.3, 0.02}, {1, 0.3, 0.02}, {1, 0, 0.5}},
                 {{0, 1, 2, 4}, {0, 1, 3, 4}});
  TetMesh flat = before;
  set_boundary(flat);
  TetFlipStats st;
  TetMesh m = flat;
  flip_tets(m, {}, &st);  // coplanar only: nothing
  EXPECT_EQ(st.boundary_edge_removals, 0u);
  EXPECT_EQ(m.cells, flat.cells);
  TetFlipParams p;
  p.boundary_bend = 5;  // below the bend: nothing either
  flip_tets(m, p, &st);
  EXPECT_EQ(st.boundary_edge_removals, 0u);
  p.boundary_bend = 10;
  flip_tets(m, p, &st);
  EXPECT_EQ(st.boundary_edge_removals, 1u);
  EXPECT_EQ(st.bent_boundary_edge_removals, 1u);
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_GT(worst_quality(m), worst_quality(flat));
  const auto v = is_conforming(m);
  EXPECT_TRUE(v.ok) << v.message;
  // The domain lost the sliver: volume before - |abcd|, every tet positive.
  double v0 = 0, v1 = 0;
  for (const auto& c : flat.cells) v0 += volume(flat, c);
  for (const auto& c : m.cells) {
    EXPECT_GT(volume(m, c), 0);
    v1 += volume(m, c);
  }
  const TetMesh sliver = from_cells(before.vertices, {{0, 1, 2, 3}});
  EXPECT_NEAR(v1, v0 - volume(sliver, sliver.cells[0]), 1e-12);
  // The new bottom: two triangles on cd with the bottom's marker, the boundary the cells' own.
  TetMesh expected = m;
  set_boundary(expected);
  std::multiset<int> got(m.boundary_marker.begin(), m.boundary_marker.end()),
      want(flat.boundary_marker.begin(), flat.boundary_marker.end());
  EXPECT_EQ(got, want);
  std::set<std::array<std::uint32_t, 3>> g, w;
  for (auto f : m.boundary) std::sort(f.begin(), f.end()), g.insert(f);
  for (auto f : expected.boundary) std::sort(f.begin(), f.end()), w.insert(f);
  EXPECT_EQ(g, w);
  EXPECT_EQ(g.count({0, 1, 2}) + g.count({0, 1, 3}), 0u) << "the old diagonal ab is gone";
  EXPECT_EQ(g.count({0, 2, 3}) + g.count({1, 2, 3}), 2u) << "the new diagonal cd";
  TetFlipParams bad;
  bad.boundary_bend = 90;
  EXPECT_THROW(flip_tets(m, bad), ParameterError);
}

TEST(TetFlips, on_a_roughened_stuffed_mesh_keep_everything_but_mend_tets) {
  const auto s =
      io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/torus.off");
  TetMesh m = mesh_surface(s);
  std::mt19937 rng(7);
  std::vector<char> on_boundary(m.vertices.size(), 0);
  for (const auto& f : m.boundary)
    for (auto v : f) on_boundary[v] = 1;
  // Move a tenth of the interior vertices by up to 0.3 finest sides (they stay valid: checked).
  const double h = 0.3 * 0.0625;
  std::uniform_real_distribution<double> u(-h, h);
  std::vector<std::vector<std::uint32_t>> star(m.vertices.size());
  for (std::uint32_t c = 0; c < m.cells.size(); ++c)
    for (auto v : m.cells[c]) star[v].push_back(c);
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
    if (on_boundary[v] || v % 10 != 0) continue;
    const Vec<3> old = m.vertices[v];
    for (int k = 0; k < 3; ++k) m.vertices[v][k] += u(rng);
    bool ok = true;
    for (auto c : star[v]) ok = ok && volume(m, m.cells[c]) > 0;
    if (!ok) m.vertices[v] = old;
  }
  const TetMesh before = m;
  // Interior flips only: the boundary list stays as it is.
  TetFlipParams interior;
  interior.boundary_flips = false;
  TetFlipStats st;
  flip_tets(m, interior, &st);
  EXPECT_GT(st.flips23 + st.edge_removals, 0u);
  EXPECT_EQ(st.boundary_edge_removals, 0u);
  EXPECT_LT(st.bad_after, st.bad_before);
  EXPECT_EQ(m.boundary, before.boundary);
  expect_sound_flips(before, m);
  expect_flips_to(before, m, interior);  // deterministic
  // With boundary edge removal (the torus's facets are flat): the same, the boundary changed
  // only within planes and markers.
  TetMesh all = before;
  TetFlipStats st2;
  flip_tets(all, {}, &st2);
  EXPECT_GT(st2.boundary_edge_removals, 0u);
  EXPECT_LE(st2.bad_after, st.bad_after + st.bad_after / 10);
  EXPECT_EQ(all.boundary.size(), before.boundary.size());
  expect_sound_flips(before, all);
  // Passes after the first visit only the tets near the last pass's flips: the same flips as
  // passes over every bad tet, with and without an active set.
  ASSERT_GT(st2.passes, 2);
  for (bool with_active : {false, true}) {
    TetFlipParams p;
    if (with_active) {
      p.active.assign(before.vertices.size(), 0);
      for (std::uint32_t v = 0; v < p.active.size(); v += 2) p.active[v] = 1;
    }
    TetMesh focused = before, full = before;
    flip_tets(focused, p);
    p.focus_passes = false;
    flip_tets(full, p);
    EXPECT_EQ(focused.cells, full.cells) << with_active;
    EXPECT_EQ(focused.cell_region, full.cell_region) << with_active;
    EXPECT_EQ(focused.boundary, full.boundary) << with_active;
  }
  // On the part of the mesh around the active vertices (sub_mesh.h), put back: the flips on the
  // whole mesh, tet for tet in the same order (every flip is at an active vertex, all of whose
  // tets are in the part). Cut out and put back without a change: the mesh as it was.
  TetFlipParams p;
  p.active.assign(before.vertices.size(), 0);
  for (std::uint32_t v = 0; v < p.active.size(); v += 3) p.active[v] = 1;
  TetMesh whole = before;
  TetFlipStats sw;
  flip_tets(whole, p, &sw);
  ASSERT_GT(sw.flips23 + sw.edge_removals, 0u);
  TetMesh m2 = before;
  SubMesh part = cut_out(m2, p.active, 0);
  EXPECT_LT(part.mesh.cells.size(), before.cells.size());
  TetMesh same = before;
  put_back(same, part);
  EXPECT_EQ(same.cells, before.cells);
  EXPECT_EQ(same.boundary, before.boundary);
  TetFlipParams local = p;
  local.active.assign(part.global.size(), 0);
  for (std::uint32_t l = 0; l < part.global.size(); ++l) local.active[l] = p.active[part.global[l]];
  TetFlipStats sp;
  flip_tets(part.mesh, local, &sp);
  EXPECT_EQ(sp.flips23, sw.flips23);
  EXPECT_EQ(sp.edge_removals, sw.edge_removals);
  put_back(m2, part);
  EXPECT_EQ(m2.cells, whole.cells);
  EXPECT_EQ(m2.cell_region, whole.cell_region);
  EXPECT_EQ(m2.boundary, whole.boundary);
  EXPECT_EQ(m2.boundary_marker, whole.boundary_marker);
  EXPECT_THROW(cut_out(before, std::vector<char>(3, 1), 0), ParameterError);
  EXPECT_THROW(cut_out(before, p.active, -1), ParameterError);
}

TEST(TetFlips, only_active_vertices_flip_and_parameters_are_checked) {
  const auto s =
      io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/torus.off");
  TetMesh m = mesh_surface(s);
  TetFlipParams p;
  p.active.assign(m.vertices.size(), 0);
  const TetMesh before = m;
  TetFlipStats st;
  flip_tets(m, p, &st);
  EXPECT_EQ(m.cells, before.cells);
  EXPECT_EQ(st.flips23 + st.edge_removals, 0u);
  p.active.pop_back();
  EXPECT_THROW(flip_tets(m, p), ParameterError);
  EXPECT_THROW(flip_tets(m, {.min_target = 70, .max_target = 150, .passes = 1, .active = {}}),
               ParameterError);
  EXPECT_THROW(flip_tets(m, {.min_target = 18, .max_target = 150, .passes = -1, .active = {}}),
               ParameterError);
}

}  // namespace
}  // namespace treemesh::mesh
