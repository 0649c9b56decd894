// Boundary groups of surface files and the formats that carry them beyond OFF/OBJ/STL/PLY
// (io/surface_reader.h): OBJ usemtl, TetGen .smesh and 3D .poly with facet markers (and their
// missing orientation), Gmsh .msh surfaces with physical names; orient_consistently on its own.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/geometry/surface_edges.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/surface/surface_check.h"

namespace treemesh::io {
namespace {

using mesh::check_closed_surface;
using mesh::TriangleSurface;

class SurfaceGroups : public testing::TempDirTest {};

/// Unit cube, vertex x + 2y + 4z at (x, y, z); quads with their side: 0 x=0, 1 x=1, 2 y=0,
/// 3 y=1, 4 z=0, 5 z=1 (outward).
const char* const kCubeVertices[8] = {"0 0 0", "1 0 0", "0 1 0", "1 1 0",
                                      "0 0 1", "1 0 1", "0 1 1", "1 1 1"};
const std::array<std::array<int, 4>, 6> kCubeQuads = {
    {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}};

/// The signed volume of a closed surface (positive: outward).
double volume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    const auto &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6;
  }
  return v;
}

TEST_F(SurfaceGroups, obj_usemtl_names_groups_when_there_is_no_g_or_o) {
  std::string t;
  for (const char* v : kCubeVertices) t += std::string("v ") + v + "\n";
  const char* mat[6] = {"inlet", "outlet", "wall", "wall", "wall", "wall"};
  for (int q = 0; q < 6; ++q) {
    t += std::string("usemtl ") + mat[q] + "\nf";
    for (int k : kCubeQuads[q]) t += " " + std::to_string(k + 1);
    t += "\n";
  }
  const TriangleSurface s = read_surface(write("duct.obj", t));
  EXPECT_EQ(s.tag_names, (std::vector<std::string>{"inlet", "outlet", "wall"}));
  EXPECT_EQ(s.triangle_tag, (std::vector<int>{0, 0, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2}));
  EXPECT_NO_THROW(check_closed_surface(s));
  // With a g statement as well, g decides (usemtl is then only a material).
  const TriangleSurface g = read_surface(write("g.obj", "g part\n" + t));
  EXPECT_EQ(g.tag_names, (std::vector<std::string>{"part"}));
  EXPECT_EQ(g.triangle_tag, std::vector<int>(12, 0));
}

/// The cube as .smesh: facets with markers side + 10, every other facet reversed (TetGen's
/// facets have no orientation), nodes from `base`.
std::string cube_smesh(int base, bool markers) {
  std::string t = "# a cube\n8 3 0 0\n";
  for (int i = 0; i < 8; ++i) t += std::to_string(i + base) + " " + kCubeVertices[i] + "\n";
  t += "6 " + std::string(markers ? "1" : "0") + "\n";
  for (int q = 0; q < 6; ++q) {
    auto c = kCubeQuads[q];
    if (q % 2) std::reverse(c.begin(), c.end());
    t += "4";
    for (int k : c) t += " " + std::to_string(k + base);
    if (markers) t += " " + std::to_string(q + 10);
    t += "\n";
  }
  return t + "0\n0\n";
}

TEST_F(SurfaceGroups, smesh_markers_become_tags_and_facets_are_oriented_consistently) {
  for (int base : {0, 1}) {
    const TriangleSurface s = read_surface(write("cube.smesh", cube_smesh(base, true)));
    ASSERT_EQ(s.triangles.size(), 12u);
    EXPECT_EQ(s.triangle_tag, (std::vector<int>{10, 10, 11, 11, 12, 12, 13, 13, 14, 14, 15, 15}));
    EXPECT_TRUE(s.tag_names.empty());
    EXPECT_NO_THROW(check_closed_surface(s));  // consistent orientation
    EXPECT_NEAR(std::abs(volume(s)), 1.0, 1e-12);
  }
  const TriangleSurface u = read_surface(write("plain.smesh", cube_smesh(0, false)));
  EXPECT_EQ(u.triangle_tag, std::vector<int>(12, 0));  // one component
}

TEST_F(SurfaceGroups, smesh_nodes_from_the_node_file_when_part_one_is_empty) {
  std::string node = "8 3 0 0\n", smesh = cube_smesh(0, true);
  for (int i = 0; i < 8; ++i) node += std::to_string(i) + " " + kCubeVertices[i] + "\n";
  smesh = "0 3 0 0\n" + smesh.substr(smesh.find("6 1\n"));
  write("box.node", node);
  const TriangleSurface s = read_surface(write("box.smesh", smesh));
  EXPECT_EQ(s.vertices.size(), 8u);
  EXPECT_NO_THROW(check_closed_surface(s));
}

TEST_F(SurfaceGroups, poly_facets_with_several_polygons_and_segments) {
  // The cube's z=1 side as two triangles in one facet plus a segment (a constraint: no face).
  std::string t = "8 3 0 0\n";
  for (int i = 0; i < 8; ++i) t += std::to_string(i + 1) + " " + kCubeVertices[i] + "\n";
  t += "6 1\n";
  for (int q = 0; q < 5; ++q) {
    t += "1 0 " + std::to_string(q) + "\n4";
    for (int k : kCubeQuads[q]) t += " " + std::to_string(k + 1);
    t += "\n";
  }
  t += "3 0 5\n3 5 6 8\n3 5 8 7\n2 5 8\n";
  t += "0\n0\n";
  const TriangleSurface s = read_surface(write("cube.poly", t));
  ASSERT_EQ(s.triangles.size(), 12u);
  EXPECT_EQ(s.triangle_tag, (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5}));
  EXPECT_NO_THROW(check_closed_surface(s));
}

TEST_F(SurfaceGroups, tetgen_errors_name_line_and_element) {
  const auto expect = [&](const std::string& name, const std::string& text,
                          std::vector<std::string> parts) {
    try {
      read_surface(write(name, text));
      ADD_FAILURE() << name << ": no exception";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
    }
  };
  std::string cube = cube_smesh(0, true);
  expect("dim.smesh", "8 2 0 0\n", {"dim.smesh:1:", "dimension is 2"});
  std::string seq = cube;
  seq.replace(seq.find("\n3 1 1 0"), 8, "\n5 1 1 0");
  expect("seq.smesh", seq, {"seq.smesh:6:", "out of sequence"});
  std::string bad = cube;
  bad.replace(bad.find("4 0 4 6 2"), 9, "4 0 4 6 9");
  expect("ref.smesh", bad, {"ref.smesh:12:", "facet 1 references node 9", "numbered 0..7"});
  expect("short.smesh", cube.substr(0, cube.find("4 0 4 6 2")), {"short.smesh", "end of file"});
  expect("hole.poly", "3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n1 0\n1 1\n3 1 2 3\n1 0.1 0.1 0\n",
         {"hole.poly:6:", "facet 1 has 1 hole", "facet holes are not supported"});
  expect("nan.smesh", "1 3 0 0\n0 0 nan 0\n", {"nan.smesh:2:", "node 0", "not finite"});
  write("gone.smesh", "0 3 0 0\n1 0\n3 0 1 2\n");
  EXPECT_THROW(read_surface(path("gone.smesh")), IoError);  // gone.node is missing
}

/// The cube as an ASCII .msh surface, version 4.1 or 2.2, triangles of side q in physical
/// surface q + 1, named for the first three sides only.
std::string cube_msh(bool v41) {
  std::string t =
      v41 ? "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" : "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  t += "$PhysicalNames\n3\n2 1 \"inlet pipe\"\n2 2 \"outlet\"\n2 3 \"wall\"\n$EndPhysicalNames\n";
  std::vector<std::array<int, 4>> tris;  // corner a, b, c, side
  for (int q = 0; q < 6; ++q) {
    const auto& c = kCubeQuads[q];
    tris.push_back({c[0], c[1], c[2], q});
    tris.push_back({c[0], c[2], c[3], q});
  }
  if (v41) {
    t += "$Entities\n0 0 6 0\n";
    for (int q = 0; q < 6; ++q)
      t += std::to_string(q + 1) + " 0 0 0 1 1 1 1 " + std::to_string(q + 1) + " 0\n";
    t += "$EndEntities\n$Nodes\n1 8 1 8\n2 1 0 8\n";
    for (int i = 1; i <= 8; ++i) t += std::to_string(i) + "\n";
    for (const char* v : kCubeVertices) t += std::string(v) + "\n";
    t += "$EndNodes\n$Elements\n6 12 1 12\n";
    for (int q = 0; q < 6; ++q) {
      t += "2 " + std::to_string(q + 1) + " 2 2\n";
      for (int k = 0; k < 2; ++k) {
        const auto& x = tris[2 * q + k];
        t += std::to_string(2 * q + k + 1) + " " + std::to_string(x[0] + 1) + " " +
             std::to_string(x[1] + 1) + " " + std::to_string(x[2] + 1) + "\n";
      }
    }
  } else {
    t += "$Nodes\n8\n";
    for (int i = 0; i < 8; ++i) t += std::to_string(i + 1) + " " + kCubeVertices[i] + "\n";
    t += "$EndNodes\n$Elements\n12\n";
    for (int e = 0; e < 12; ++e) {
      const auto& x = tris[e];
      t += std::to_string(e + 1) + " 2 2 " + std::to_string(x[3] + 1) + " " +
           std::to_string(x[3] + 1) + " " + std::to_string(x[0] + 1) + " " +
           std::to_string(x[1] + 1) + " " + std::to_string(x[2] + 1) + "\n";
    }
  }
  return t + "$EndElements\n";
}

TEST_F(SurfaceGroups, msh_surface_with_physical_names_in_both_versions) {
  for (bool v41 : {true, false}) {
    const TriangleSurface s = read_surface(write("cube.msh", cube_msh(v41)));
    ASSERT_EQ(s.triangles.size(), 12u) << v41;
    EXPECT_EQ(s.triangle_tag, (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5}));
    EXPECT_EQ(s.tag_names, (std::vector<std::string>{"inlet pipe", "outlet", "wall"}));
    EXPECT_NO_THROW(check_closed_surface(s));
  }
  std::string bad = cube_msh(false);
  bad.replace(bad.find("\"outlet\""), 8, "\"outlet");
  EXPECT_THROW(read_surface(write("bad.msh", bad)), ParseError);
}

/// Two unit cubes 3 apart (triangles 0-11 the first, 12-23 the second), outward, untagged.
TriangleSurface two_cubes() {
  TriangleSurface s;
  for (int c = 0; c < 2; ++c) {
    const auto off = static_cast<std::uint32_t>(s.vertices.size());
    for (int i = 0; i < 8; ++i)
      s.vertices.push_back({double(i & 1) + 3 * c, double((i >> 1) & 1), double(i >> 2)});
    for (const auto& q : kCubeQuads) {
      s.triangles.push_back({off + q[0], off + q[1], off + q[2]});
      s.triangles.push_back({off + q[0], off + q[2], off + q[3]});
    }
  }
  return s;
}

TEST(OrientConsistently, random_flips_of_a_closed_surface_are_undone_per_component) {
  // Two cubes (apart), each triangle flipped at random: afterwards each component agrees with
  // its first triangle, so the surface passes the orientation check.
  TriangleSurface s = two_cubes();
  const TriangleSurface original = s;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    s = original;
    for (auto& t : s.triangles)
      if (rng() % 2) std::swap(t[1], t[2]);
    const bool first_a = s.triangles[0] == original.triangles[0];
    const bool first_b = s.triangles[12] == original.triangles[12];
    mesh::orient_consistently(s);
    EXPECT_NO_THROW(check_closed_surface(s));
    for (int t = 0; t < 24; ++t) {
      const bool keep = t < 12 ? first_a : first_b;
      auto want = original.triangles[t];
      if (!keep) std::swap(want[1], want[2]);
      EXPECT_EQ(s.triangles[t], want) << trial << " " << t;
    }
  }
}

TEST(GroupBorderEdges, counts_the_edges_whose_triangles_carry_different_tags) {
  // Two cubes apart, tags per component: no border. One cube with a tag per side: its 12 edges.
  // The two sides x = 0 and x = 1 tagged 1, the rest 0: the 8 edges around those two sides.
  TriangleSurface s = two_cubes();
  s.triangle_tag = mesh::components(s);
  EXPECT_EQ(mesh::group_border_edges(s), 0u);
  for (std::size_t t = 0; t < 12; ++t) s.triangle_tag[t] = static_cast<int>(t / 2);  // cube 1
  for (std::size_t t = 12; t < 24; ++t) s.triangle_tag[t] = 10;
  EXPECT_EQ(mesh::group_border_edges(s), 12u);
  for (std::size_t t = 0; t < 12; ++t) s.triangle_tag[t] = t < 4 ? 1 : 0;
  EXPECT_EQ(mesh::group_border_edges(s), 8u);
  s.triangle_tag.assign(24, 3);
  EXPECT_EQ(mesh::group_border_edges(s), 0u);
  s.triangle_tag.clear();  // no tags at all
  EXPECT_EQ(mesh::group_border_edges(s), 0u);
}

}  // namespace
}  // namespace treemesh::io
