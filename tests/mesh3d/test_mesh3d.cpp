// The 3D mesher mesh3d/mesh3d.h) on surfaces built in code: icospheres (outward, inward, nested:
// a cavity), a cube and a torus-like ring. After every run: is_conforming (closed, consistently
// oriented boundary), every dihedral angle in the preset's range, the volume close to the
// enclosed one, boundary tags from the input, and orientation independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <vector>

#include "support/paths.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"

namespace treemesh::mesh {
namespace {

/// An icosphere of the given radius and centre, `levels` subdivisions, outward oriented.
TriangleSurface icosphere(double r, const Vec<3>& c, int levels, int tag = 0) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec<3>> v{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                        {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f{
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto m = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2});
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (const auto& tr : f) {
      const auto a = m(tr[0], tr[1]), b = m(tr[1], tr[2]), cc = m(tr[2], tr[0]);
      g.push_back({tr[0], a, cc});
      g.push_back({tr[1], b, a});
      g.push_back({tr[2], cc, b});
      g.push_back({a, b, cc});
    }
    f = g;
  }
  TriangleSurface s;
  for (auto p : v) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    s.vertices.push_back({c[0] + r * p[0] / n, c[1] + r * p[1] / n, c[2] + r * p[2] / n});
  }
  s.triangles = f;
  s.triangle_tag.assign(f.size(), tag);
  return s;
}

TriangleSurface flipped(TriangleSurface s) {
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

TriangleSurface merged(const TriangleSurface& a, const TriangleSurface& b) {
  TriangleSurface s = a;
  const auto base = static_cast<std::uint32_t>(s.vertices.size());
  s.vertices.insert(s.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) s.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  s.triangle_tag.insert(s.triangle_tag.end(), b.triangle_tag.begin(), b.triangle_tag.end());
  return s;
}

double polyhedron_volume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    const auto &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return v;
}

struct Checked {
  TetMesh m;
  Mesh3dStats st;
  double volume = 0, min_dihedral = 180, max_dihedral = 0;
};

Checked mesh_and_check(const TriangleSurface& s, const Mesh3dParams& p = {}) {
  Checked r;
  r.m = mesh_surface(s, p, &r.st);
  const auto conf = is_conforming(r.m);
  EXPECT_TRUE(conf.ok) << conf.message;
  for (const auto& c : r.m.cells) {
    const auto q = cell_quality<3>({r.m.vertices[c[0]], r.m.vertices[c[1]], r.m.vertices[c[2]],
                                    r.m.vertices[c[3]]});
    EXPECT_EQ(q.orientation, 1);
    r.volume += q.measure;
    r.min_dihedral = std::min(r.min_dihedral, q.min_angle);
    r.max_dihedral = std::max(r.max_dihedral, q.max_angle);
  }
  EXPECT_GE(r.min_dihedral, p.stuffing.preset.min_dihedral - 1e-6);
  EXPECT_LE(r.max_dihedral, p.stuffing.preset.max_dihedral + 1e-6);
  return r;
}

TEST(Mesh3d, icosphere_volume_tags_and_grading) {
  const TriangleSurface s = icosphere(1.0, {0.1, -0.2, 0.3}, 3, 7);
  Mesh3dParams p;
  p.min_size = 0.08;
  const Checked r = mesh_and_check(s, p);
  const double v = polyhedron_volume(s);
  EXPECT_NEAR(r.volume, v, 0.03 * v);
  for (int tag : r.m.boundary_marker) EXPECT_EQ(tag, 7);
  EXPECT_LE(r.st.finest_side, 0.08);
  EXPECT_GT(r.st.finest_side, 0.04);
  // Graded: far fewer leaves than a uniform tree at the finest level over the root.
  EXPECT_LT(double(r.st.leaves), 0.5 * std::pow(2.0, 3 * r.st.depth));
}

TEST(Mesh3d, the_smoothing_option_raises_the_minimum_and_keeps_the_rest) {
  const TriangleSurface s = icosphere(1.0, {0, 0, 0}, 3);
  Mesh3dParams p;
  p.min_size = 0.1;
  const Checked plain = mesh_and_check(s, p);
  p.smooth = true;
  p.smooth_flips = false;
  const Checked moved = mesh_and_check(s, p);  // smoothing alone: the connectivity stays
  EXPECT_EQ(moved.m.cells, plain.m.cells);
  EXPECT_EQ(moved.m.boundary, plain.m.boundary);
  p.smooth_flips = true;
  const Checked smooth = mesh_and_check(s, p);  // conforming, positive, in the proven range
  EXPECT_GT(smooth.st.flips.flips23 + smooth.st.flips.edge_removals, 0u);
  EXPECT_EQ(smooth.m.boundary.size(), plain.m.boundary.size());
  EXPECT_GE(smooth.min_dihedral, moved.min_dihedral);
  EXPECT_LE(smooth.max_dihedral, moved.max_dihedral + 1e-9);
  EXPECT_GT(smooth.min_dihedral, plain.min_dihedral + 5);
  EXPECT_LE(smooth.max_dihedral, plain.max_dihedral + 1e-9);
  EXPECT_DOUBLE_EQ(smooth.st.smooth.min_dihedral_before, plain.min_dihedral);
  EXPECT_GT(smooth.st.smooth.boundary_moved, 0u);
  // Boundary vertices stay on the sphere's polyhedron: within its chord gap of radius 1.
  for (const auto& f : smooth.m.boundary)
    for (auto v : f) {
      const auto& q = smooth.m.vertices[v];
      const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      EXPECT_NEAR(r, 1.0, 0.01);
    }
}

/// The smoothing pass's largest angle (issue 11 asks for 130 degrees on fandisk): the bundled
/// torus here, fandisk from the corpus when ../shared is beside the clone.
TEST(Mesh3d, the_smoothing_option_lowers_the_largest_angle_to_130_degrees) {
  struct Case {
    std::filesystem::path file;
    double min_floor, max_cap;  // measured: torus [28.81, 120.00], fandisk [25.00, 126.51]
  };
  const std::filesystem::path corpus =
      std::filesystem::path(treemesh::testing::shared_dir()) / "corpus" / "surfaces";
  for (const Case& c :
       {Case{std::filesystem::path(treemesh::testing::source_dir()) / "meshes" / "torus.off", 25,
             121},
        Case{corpus / "fandisk.off", 24.9, 130}}) {
    if (!std::filesystem::exists(c.file)) {
      std::printf("skipped: no %s\n", c.file.string().c_str());
      continue;
    }
    Mesh3dParams p;
    p.smooth = true;
    const Checked r = mesh_and_check(io::read_surface(c.file.string()), p);
    EXPECT_GE(r.min_dihedral, c.min_floor) << c.file;
    EXPECT_LE(r.max_dihedral, c.max_cap) << c.file;
    EXPECT_GE(r.min_dihedral, r.st.smooth.min_dihedral_before) << c.file;
  }
}

TEST(Mesh3d, orientation_does_not_matter) {
  const TriangleSurface s = icosphere(1.0, {0, 0, 0}, 2);
  Mesh3dParams p;
  p.min_size = 0.15;
  const Checked a = mesh_and_check(s, p);
  const Checked b = mesh_and_check(flipped(s), p);
  EXPECT_EQ(a.m.cells.size(), b.m.cells.size());
  EXPECT_NEAR(a.volume, b.volume, 1e-9 * a.volume);
}

TEST(Mesh3d, a_nested_component_is_a_cavity) {
  const TriangleSurface outer = icosphere(1.0, {0, 0, 0}, 2, 1);
  const TriangleSurface inner = icosphere(0.45, {0.05, 0, 0}, 2, 2);
  Mesh3dParams p;
  p.min_size = 0.08;
  const Checked r = mesh_and_check(merged(outer, inner), p);
  const double v = polyhedron_volume(outer) - polyhedron_volume(inner);
  EXPECT_NEAR(r.volume, v, 0.05 * v);
  std::set<int> tags(r.m.boundary_marker.begin(), r.m.boundary_marker.end());
  EXPECT_EQ(tags, (std::set<int>{1, 2}));
}

TEST(Mesh3d, presets_keep_their_ranges) {
  const TriangleSurface s = icosphere(1.0, {0.03, 0.01, -0.02}, 2);
  for (const auto& preset : {stuffing::kMinDihedralSafe, stuffing::kMaxDihedralSafe,
                             stuffing::kMinDihedralUnsafe}) {
    Mesh3dParams p;
    p.min_size = 0.2;
    p.stuffing.preset = preset;
    SCOPED_TRACE(preset.name);
    mesh_and_check(s, p);
  }
}

/// The box [0,1] x [0,t] x [0,1], turned by `angle` about the z axis: a plate of thickness t.
TriangleSurface plate(double t, double angle) {
  TriangleSurface s;
  for (int i = 0; i < 8; ++i) {
    const double x = (i & 1) ? 1 : 0, y = (i & 2) ? t : 0, z = (i & 4) ? 1 : 0;
    s.vertices.push_back({std::cos(angle) * x - std::sin(angle) * y,
                          std::sin(angle) * x + std::cos(angle) * y, z});
  }
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

/// Boundary edges used by other than two boundary triangles.
std::size_t bad_boundary_edges(const TetMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
  for (const auto& f : m.boundary)
    for (int i = 0; i < 3; ++i) ++count[std::minmax(f[i], f[(i + 1) % 3])];
  return std::size_t(std::count_if(count.begin(), count.end(), [](const auto& e) { return e.second != 2; }));
}

TEST(Mesh3d, a_plate_thinner_than_a_cell_is_repaired_to_a_manifold_boundary) {
  const TriangleSurface s = plate(0.04, 0.3);  // 0.64 cells thick, oblique to the lattice
  Mesh3dParams p;
  p.min_size = 1.0 / 16;
  const Checked r = mesh_and_check(s, p);
  EXPECT_GT(r.st.non_manifold_edges, 0u);  // the setup really produces the defect
  EXPECT_GT(r.st.repair.removed_tets, 0u);
  EXPECT_EQ(bad_boundary_edges(r.m), 0u);
  // Only a small part of the meshed material is removed (the lattice cannot hold a plate this
  // thin: the mesh before repair had a quarter of its volume).
  EXPECT_LT(r.st.repair.removed_volume, 0.2 * (r.volume + r.st.repair.removed_volume));
  p.repair_non_manifold = false;
  EXPECT_THROW(mesh_surface(s, p), InputError);
  // Resolved (2.56 cells thick): no repair, and the volume is right.
  p.min_size = 1.0 / 64;
  const Checked fine = mesh_and_check(s, p);
  EXPECT_EQ(fine.st.non_manifold_edges, 0u);
  EXPECT_NEAR(fine.volume, 0.04, 0.05 * 0.04);
}

TEST(Mesh3d, one_region_per_solid_largest_first) {
  const TriangleSurface big = icosphere(1.0, {0, 0, 0}, 2, 1);
  const TriangleSurface small = icosphere(0.5, {2.0, 0.1, 0}, 2, 2);
  Mesh3dParams p;
  p.min_size = 0.1;
  const Checked r = mesh_and_check(merged(small, big), p);
  EXPECT_EQ(r.st.regions, 2u);
  double vol[2] = {0, 0};
  for (std::size_t t = 0; t < r.m.cells.size(); ++t) {
    ASSERT_TRUE(r.m.cell_region[t] == 0 || r.m.cell_region[t] == 1);
    const auto& c = r.m.cells[t];
    // Region 1 is the small sphere (x > 1.25), region 0 the big one.
    EXPECT_EQ(r.m.cell_region[t], r.m.vertices[c[0]][0] > 1.25 ? 1 : 0);
    vol[r.m.cell_region[t]] += volume6(r.m, c) / 6;
  }
  EXPECT_GT(vol[0], vol[1]);
  // A cavity does not make a second region.
  const Checked cav = mesh_and_check(merged(big, icosphere(0.45, {0.05, 0, 0}, 2, 3)), p);
  EXPECT_EQ(cav.st.regions, 1u);
}

TEST(Mesh3d, bad_parameters) {
  const TriangleSurface s = icosphere(1.0, {0, 0, 0}, 1);
  Mesh3dParams p;
  p.min_size = 1e-9;
  EXPECT_THROW(mesh_surface(s, p), ParameterError);
  EXPECT_THROW(mesh_surface(TriangleSurface{}), InputError);
  for (int levels : {-1, 9}) {
    Mesh3dParams r;
    r.retry_levels = levels;
    EXPECT_THROW(mesh_surface(s, r), ParameterError) << levels;
  }
}

}  // namespace
}  // namespace treemesh::mesh
