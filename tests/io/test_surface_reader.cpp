// Tests of treemesh::io::read_surface: a cube (quad faces) and a tetrahedron in every format
// (OFF, OBJ, ascii and binary STL, ascii and both binary PLY byte orders), groups and tags (OBJ
// g/o, multi-solid STL, a PLY face property), polygon triangulation (convex fan, non-convex ear
// clipping), STL welding, and every error path with its message (file, line, element); and, as an
// independent check, the corpus (../shared/corpus, skipped when absent) read by CGAL's readers.

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.h"
#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/surface/surface_check.h"

namespace {

using treemesh::InputError;
using treemesh::IoError;
using treemesh::ParameterError;
using treemesh::ParseError;
using treemesh::Vec;
using treemesh::io::read_surface;
using treemesh::mesh::check_closed_surface;
using treemesh::mesh::TriangleSurface;
using Tri = std::array<std::uint32_t, 3>;

// ---------------------------------------------------------------------------------------------
// Shapes and their files

struct Shape {
  std::vector<Vec<3>> v;
  std::vector<std::vector<std::uint32_t>> f;
};

/// The unit tetrahedron, faces outward.
Shape tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
          {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}

/// The unit cube, vertex x + 2y + 4z at (x, y, z), six outward quads.
Shape cube() {
  Shape s;
  for (int i = 0; i < 8; ++i) s.v.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  s.f = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return s;
}

/// The faces fanned from their first corner: what the reader makes of convex polygons.
std::vector<Tri> fanned(const Shape& s) {
  std::vector<Tri> t;
  for (const auto& f : s.f)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) t.push_back({f[0], f[k], f[k + 1]});
  return t;
}

/// The corner coordinates of every triangle (to compare welded soups with indexed files).
std::vector<std::array<Vec<3>, 3>> corner_points(const std::vector<Vec<3>>& v,
                                                 const std::vector<Tri>& t) {
  std::vector<std::array<Vec<3>, 3>> c;
  for (const auto& x : t) c.push_back({v[x[0]], v[x[1]], v[x[2]]});
  return c;
}

std::string str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

/// Appends " N" (piece by piece: " " + std::to_string trips GCC 12's -Wrestrict).
template <class T>
void append_number(std::string& t, T n) {
  t += ' ';
  t += std::to_string(n);
}

std::string xyz(const Vec<3>& p) { return str(p[0]) + " " + str(p[1]) + " " + str(p[2]); }

std::string off(const Shape& s) {
  std::string t = "OFF\n" + std::to_string(s.v.size()) + " " + std::to_string(s.f.size()) + " 0\n";
  for (const auto& p : s.v) t += xyz(p) + "\n";
  for (const auto& f : s.f) {
    t += std::to_string(f.size());
    for (auto i : f) append_number(t, i);
    t += "\n";
  }
  return t;
}

std::string obj_vertices(const Shape& s) {
  std::string t;
  for (const auto& p : s.v) t += "v " + xyz(p) + "\n";
  return t;
}

std::string obj_face(const std::vector<std::uint32_t>& f, std::uint32_t offset = 0) {
  std::string t = "f";
  for (auto i : f) append_number(t, i + 1 + offset);
  return t + "\n";
}

std::string obj(const Shape& s) {
  std::string t = "# test\n" + obj_vertices(s);
  for (const auto& f : s.f) t += obj_face(f);
  return t;
}

std::string stl_solid(const Shape& s, const std::string& name) {
  std::string t = "solid " + name + "\n";
  for (const auto& x : fanned(s)) {
    t += "  facet normal 0 0 0\n    outer loop\n";
    for (auto i : x) t += "      vertex " + xyz(s.v[i]) + "\n";
    t += "    endloop\n  endfacet\n";
  }
  return t + "endsolid " + name + "\n";
}

template <class T>
void put(std::string& out, T value, bool big = false) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string stl_binary(const Shape& s, const std::string& header = "binary STL from a test") {
  std::string t = header;
  t.resize(80, ' ');
  const auto tris = fanned(s);
  put(t, static_cast<std::uint32_t>(tris.size()));
  for (const auto& x : tris) {
    for (int k = 0; k < 3; ++k) put(t, 0.0f);
    for (auto i : x)
      for (double c : s.v[i]) put(t, static_cast<float>(c));
    put(t, std::uint16_t{0});
  }
  return t;
}

/// A PLY header for s: vertex x y z (float) plus a uchar colour, face vertex_indices plus an
/// int `tag` when `tags` is given.
std::string ply_header(const Shape& s, const std::string& format, bool tags) {
  return "ply\nformat " + format + " 1.0\ncomment a test\nelement vertex " +
         std::to_string(s.v.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
         "element face " + std::to_string(s.f.size()) +
         "\nproperty list uchar int vertex_indices\n" + (tags ? "property int tag\n" : "") +
         "end_header\n";
}

std::string ply_ascii(const Shape& s, const std::vector<int>& tags = {}) {
  std::string t = ply_header(s, "ascii", !tags.empty());
  for (const auto& p : s.v) t += xyz(p) + " 255\n";
  for (std::size_t k = 0; k < s.f.size(); ++k) {
    t += std::to_string(s.f[k].size());
    for (auto i : s.f[k]) append_number(t, i);
    if (!tags.empty()) append_number(t, tags[k]);
    t += "\n";
  }
  return t;
}

std::string ply_binary(const Shape& s, bool big, const std::vector<int>& tags = {}) {
  std::string t =
      ply_header(s, big ? "binary_big_endian" : "binary_little_endian", !tags.empty());
  for (const auto& p : s.v) {
    for (double c : p) put(t, static_cast<float>(c), big);
    put(t, std::uint8_t{255}, big);
  }
  for (std::size_t k = 0; k < s.f.size(); ++k) {
    put(t, static_cast<std::uint8_t>(s.f[k].size()), big);
    for (auto i : s.f[k]) put(t, static_cast<std::int32_t>(i), big);
    if (!tags.empty()) put(t, static_cast<std::int32_t>(tags[k]), big);
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Fixture

class SurfaceReader : public treemesh::testing::TempDirTest {
 protected:
  /// Expects a ParseError for `path` at `line` whose message starts "PATH:LINE: " and contains
  /// every word; returns the message.
  static std::string expect_parse_error(const std::string& path, std::size_t line,
                                        std::initializer_list<std::string> words) {
    try {
      read_surface(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), path) << msg;
      EXPECT_EQ(e.line(), line) << msg;
      EXPECT_EQ(msg.rfind(path + ":" + std::to_string(line) + ": ", 0), 0u) << msg;
      for (const auto& w : words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
      return msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected ParseError, got: " << e.what();
    }
    return "";
  }

  /// Expects an exception of kind E (not a ParseError) naming the path and every word.
  template <class E>
  static void expect_error(const std::string& path, std::initializer_list<std::string> words) {
    try {
      read_surface(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const ParseError& e) {
      ADD_FAILURE() << "unexpected ParseError: " << e.what();
    } catch (const E& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      for (const auto& w : words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
  }

  /// Reads `content` as file `name`, expects exactly the shape's vertices and fanned faces,
  /// one component (tag 0), no names, and a closed surface.
  void expect_indexed(const std::string& name, const std::string& content, const Shape& shape) {
    SCOPED_TRACE(name);
    const auto p = write(name, content);
    const TriangleSurface s = read_surface(p);
    EXPECT_EQ(s.source, p);
    EXPECT_EQ(s.vertices, shape.v);
    EXPECT_EQ(s.triangles, fanned(shape));
    EXPECT_EQ(s.triangle_tag, std::vector<int>(s.triangles.size(), 0));
    EXPECT_TRUE(s.tag_names.empty());
    EXPECT_NO_THROW(check_closed_surface(s));
  }

  /// As expect_indexed for a soup (STL): the same triangles by coordinates, welded vertices.
  void expect_soup(const std::string& name, const std::string& content, const Shape& shape) {
    SCOPED_TRACE(name);
    const auto p = write(name, content);
    const TriangleSurface s = read_surface(p);
    EXPECT_EQ(s.source, p);
    EXPECT_EQ(s.vertices.size(), shape.v.size());  // welded
    EXPECT_EQ(corner_points(s.vertices, s.triangles), corner_points(shape.v, fanned(shape)));
    EXPECT_EQ(s.triangle_tag, std::vector<int>(s.triangles.size(), 0));
    EXPECT_TRUE(s.tag_names.empty());
    EXPECT_NO_THROW(check_closed_surface(s));
  }
};

// ---------------------------------------------------------------------------------------------
// Every format

TEST_F(SurfaceReader, off_cube_and_tetrahedron) {
  expect_indexed("cube.off", off(cube()), cube());
  expect_indexed("tet.off", off(tetrahedron()), tetrahedron());
}

TEST_F(SurfaceReader, obj_cube_and_tetrahedron) {
  expect_indexed("cube.obj", obj(cube()), cube());
  expect_indexed("tet.obj", obj(tetrahedron()), tetrahedron());
}

TEST_F(SurfaceReader, ascii_stl_cube_and_tetrahedron_are_welded) {
  expect_soup("cube.stl", stl_solid(cube(), "cube"), cube());
  expect_soup("tet.stl", stl_solid(tetrahedron(), ""), tetrahedron());
}

TEST_F(SurfaceReader, binary_stl_cube_and_tetrahedron_are_welded) {
  expect_soup("cube.stl", stl_binary(cube()), cube());
  expect_soup("tet.stl", stl_binary(tetrahedron()), tetrahedron());
  // A binary header may start with "solid": the size decides.
  expect_soup("solid_header.stl", stl_binary(cube(), "solid but binary"), cube());
}

TEST_F(SurfaceReader, ply_ascii_and_both_binary_byte_orders) {
  for (const Shape& s : {cube(), tetrahedron()}) {
    expect_indexed("a.ply", ply_ascii(s), s);
    expect_indexed("le.ply", ply_binary(s, false), s);
    expect_indexed("be.ply", ply_binary(s, true), s);
  }
}

TEST_F(SurfaceReader, extension_is_case_insensitive) {
  expect_indexed("CUBE.OFF", off(cube()), cube());
  expect_indexed("Tet.Ply", ply_ascii(tetrahedron()), tetrahedron());
}

// ---------------------------------------------------------------------------------------------
// Format details

TEST_F(SurfaceReader, off_variants_comments_colours_and_counts_on_the_keyword_line) {
  const Shape t = tetrahedron();
  expect_indexed("coff.off",
                 "# a comment\n\nCOFF\n4 4 6\n"
                 "0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n0 1 0 0 255 0 255\n"
                 "0 0 1 0 0 255 255\n"
                 "3 0 2 1 1 0 0\n3 0 1 3\n3 0 3 2 # comment\n3 1 2 3 0.5 0.5 0.5 1\n",
                 t);
  expect_indexed("sameline.off", "OFF 4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                                 "3 0 3 2\n3 1 2 3\n", t);
  expect_indexed("nokeyword.off", "4 4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                                  "3 0 3 2\n3 1 2 3\n", t);
  expect_indexed("noff.off", "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n"
                             "0 0 1 0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", t);
}

TEST_F(SurfaceReader, obj_corner_forms_negative_indices_and_ignored_statements) {
  const Shape t = tetrahedron();
  expect_indexed("forms.obj",
                 "mtllib x.mtl\nv 0 0 0\nv 1 0 0 1.0\nv 0 1 0 0.5 0.5 0.5\nv 0 0 1\n"
                 "vt 0 0\nvn 0 0 1\ns off\n"
                 "f 1/1 3/1 2/1\nf 1//1 2//1 4//1\nf 1/1/1 4/1/1 3/1/1\nf -3 -2 -1\n"
                 "l 1 2\np 3\n",
                 t);
  // A face may come before the vertices it names; a statement may continue over lines.
  expect_indexed("forward.obj",
                 "f 1 3 2\nf 1 2 \\\n 4\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 4 3\nf 2 3 4\n",
                 t);
}

TEST_F(SurfaceReader, obj_groups_become_tags_with_names) {
  // A cube in two groups: the bottom and sides in "walls", the top in "lid", then one more
  // side back in "walls"; a tetrahedron away from it in an object "tet".
  const Shape c = cube(), t = tetrahedron();
  std::string text = obj_vertices(c);
  for (const auto& p : t.v) text += "v " + xyz({p[0] + 5, p[1], p[2]}) + "\n";
  text += "g walls\n" + obj_face(c.f[0]) + obj_face(c.f[2]) + obj_face(c.f[3]) + "g lid\n" +
          obj_face(c.f[1]) + "g walls\n" + obj_face(c.f[4]) + obj_face(c.f[5]) + "o tet\n";
  for (const auto& f : t.f) text += obj_face(f, 8);
  const TriangleSurface s = read_surface(write("groups.obj", text));
  ASSERT_EQ(s.triangles.size(), 16u);
  EXPECT_EQ(s.tag_names, (std::vector<std::string>{"walls", "lid", "tet"}));
  EXPECT_EQ(s.triangle_tag,
            (std::vector<int>{0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 2, 2, 2, 2}));
  EXPECT_NO_THROW(check_closed_surface(s));

  // Faces before the first group statement are in "default"; an empty `g` is "default" too.
  const TriangleSurface d = read_surface(write(
      "default.obj", obj_vertices(t) + obj_face(t.f[0]) + "g  side  one \n" + obj_face(t.f[1]) +
                         "g\n" + obj_face(t.f[2]) + "o x\n" + obj_face(t.f[3])));
  EXPECT_EQ(d.tag_names, (std::vector<std::string>{"default", "side one", "x"}));
  EXPECT_EQ(d.triangle_tag, (std::vector<int>{0, 1, 0, 2}));
}

TEST_F(SurfaceReader, without_groups_the_tag_is_the_connected_component) {
  // Two tetrahedra in one OFF file: components 0 and 1 in the order of their first triangle.
  const Shape t = tetrahedron();
  std::string text = "OFF\n8 8 0\n";
  for (const auto& p : t.v) text += xyz({p[0] + 3, p[1], p[2]}) + "\n";
  for (const auto& p : t.v) text += xyz(p) + "\n";
  const std::uint32_t order[8][2] = {{4, 0}, {0, 0}, {4, 1}, {4, 2},
                                     {0, 1}, {0, 2}, {4, 3}, {0, 3}};
  for (const auto& [offset, face] : order) {
    text += "3";
    for (auto i : t.f[face]) append_number(text, i + offset);
    text += "\n";
  }
  const TriangleSurface s = read_surface(write("two.off", text));
  EXPECT_EQ(s.triangle_tag, (std::vector<int>{0, 1, 0, 0, 1, 1, 0, 1}));
  EXPECT_TRUE(s.tag_names.empty());
  EXPECT_NO_THROW(check_closed_surface(s));
}

TEST_F(SurfaceReader, multi_solid_ascii_stl_gives_one_tag_per_solid) {
  Shape far = tetrahedron();
  for (auto& p : far.v) p[0] += 5;
  const auto p = write("two.stl", stl_solid(cube(), "block") + "\n" + stl_solid(far, "") +
                                      stl_solid(far, "block"));
  const TriangleSurface s = read_surface(p);
  ASSERT_EQ(s.triangles.size(), 20u);
  EXPECT_EQ(s.vertices.size(), 12u);  // the two copies of `far` weld onto each other
  EXPECT_EQ(s.tag_names, (std::vector<std::string>{"block", "", "block"}));
  std::vector<int> tags(12, 0);
  tags.resize(16, 1);
  tags.resize(20, 2);
  EXPECT_EQ(s.triangle_tag, tags);
}

TEST_F(SurfaceReader, stl_welding_merges_equal_coordinates_including_signed_zero) {
  // The cube with -0 for some zero coordinates: still 8 vertices.
  Shape c = cube();
  std::string text = stl_binary(c);
  const std::size_t first_vertex = 84 + 12;  // facet 0, corner 0 (vertex 0 = origin)
  const float minus_zero = -0.0f;
  std::memcpy(text.data() + first_vertex, &minus_zero, 4);
  const TriangleSurface s = read_surface(write("negzero.stl", text));
  EXPECT_EQ(s.vertices.size(), 8u);
  EXPECT_NO_THROW(check_closed_surface(s));
}

TEST_F(SurfaceReader, ply_tag_property_skipped_properties_and_elements) {
  const Shape c = cube();
  const std::vector<int> tags = {7, 7, -2, 3, 3, 7};
  std::vector<int> expected;
  for (int t : tags) expected.insert(expected.end(), 2, t);
  for (const std::string& content : {ply_ascii(c, tags), ply_binary(c, false, tags),
                                     ply_binary(c, true, tags)}) {
    const TriangleSurface s = read_surface(write("tags.ply", content));
    EXPECT_EQ(s.triangles, fanned(c));
    EXPECT_EQ(s.triangle_tag, expected);
    EXPECT_TRUE(s.tag_names.empty());
  }
  // `region` and `label` work too; a list property and an unknown element are skipped; the
  // face element may come first; `vertex_index` is accepted.
  const auto p = write("region.ply",
                       "ply\nformat ascii 1.0\nelement face 4\nproperty list uchar int "
                       "vertex_index\nproperty list uchar float texcoord\nproperty uchar region\n"
                       "element material 1\nproperty float shine\n"
                       "element vertex 4\nproperty double z\nproperty double x\nproperty double y\n"
                       "end_header\n3 0 2 1 2 0.5 0.5 4\n3 0 1 3 0 4\n3 0 3 2 0 9\n3 1 2 3 0 9\n"
                       "0.25\n0 0 0\n0 1 0\n0 0 1\n1 0 0\n");
  const TriangleSurface s = read_surface(p);
  EXPECT_EQ(s.vertices, tetrahedron().v);
  EXPECT_EQ(s.triangle_tag, (std::vector<int>{4, 4, 9, 9}));
}

TEST_F(SurfaceReader, ply_tristrips_keep_orientation_and_drop_joints) {
  // The tetrahedron as one binary strip 1 0 2 3 1 0 (4 triangles).
  std::string text =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement tristrips 1\n"
      "property list int int vertex_indices\nend_header\n";
  for (const auto& v : tetrahedron().v)
    for (double c : v) put(text, static_cast<float>(c));
  const std::vector<std::int32_t> strip = {1, 0, 2, 3, 1, 0};
  put(text, static_cast<std::int32_t>(strip.size()));
  for (auto i : strip) put(text, i);
  const auto p = write("strips.ply", text);
  const TriangleSurface s = read_surface(p);
  // Triangles (1 0 2), (2 0 3) swapped from (0 2 3), (2 3 1), (1 3 0) swapped from (3 1 0).
  EXPECT_EQ(s.triangles, (std::vector<Tri>{{1, 0, 2}, {2, 0, 3}, {2, 3, 1}, {1, 3, 0}}));
  EXPECT_NO_THROW(check_closed_surface(s));

  // Joints (repeated indices) and -1 separators.
  const auto q = write("strips2.ply",
                       "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                       "property float y\nproperty float z\nelement tristrips 1\n"
                       "property list int int vertex_indices\nend_header\n"
                       "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                       "10 1 0 2 3 3 1 -1 1 2 3\n");
  const TriangleSurface r = read_surface(q);
  EXPECT_EQ(r.triangles, (std::vector<Tri>{{1, 0, 2}, {2, 0, 3}, {1, 2, 3}}));
}

// ---------------------------------------------------------------------------------------------
// Polygons

/// Twice the signed area of triangle t projected along z.
double area2_z(const TriangleSurface& s, const Tri& t) {
  const auto& a = s.vertices[t[0]];
  const auto& b = s.vertices[t[1]];
  const auto& c = s.vertices[t[2]];
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

TEST_F(SurfaceReader, non_convex_faces_are_ear_clipped) {
  // An L-shaped prism: the hexagons start at the corner next to the reflex one, so a fan from
  // the first corner would leave the L. Area of the L = 3.
  const std::vector<std::array<double, 2>> l = {{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}};
  Shape s;
  for (double z : {0.0, 1.0})
    for (const auto& p : l) s.v.push_back({p[0], p[1], z});
  s.f.push_back({5, 4, 3, 2, 1, 0});        // bottom, clockwise seen from above: outward
  s.f.push_back({6, 7, 8, 9, 10, 11});      // top
  for (std::uint32_t i = 0; i < 6; ++i) {   // sides
    const std::uint32_t j = (i + 1) % 6;
    s.f.push_back({i, j, j + 6, i + 6});
  }
  const TriangleSurface m = read_surface(write("L.off", off(s)));
  ASSERT_EQ(m.triangles.size(), 4u + 4u + 12u);
  double bottom = 0, top = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_LT(area2_z(m, m.triangles[k]), 0) << k;  // every triangle keeps the orientation
    bottom += area2_z(m, m.triangles[k]);
  }
  for (std::size_t k = 4; k < 8; ++k) {
    EXPECT_GT(area2_z(m, m.triangles[k]), 0) << k;
    top += area2_z(m, m.triangles[k]);
  }
  EXPECT_EQ(bottom, -6);
  EXPECT_EQ(top, 6);
  EXPECT_NO_THROW(check_closed_surface(m));
}

/// A prism over the polygon `base` (counter-clockwise in z = 0) of height 1: bottom and top
/// n-gons, n quads.
Shape prism(const std::vector<std::array<double, 2>>& base) {
  Shape s;
  const auto n = static_cast<std::uint32_t>(base.size());
  for (double z : {0.0, 1.0})
    for (const auto& p : base) s.v.push_back({p[0], p[1], z});
  std::vector<std::uint32_t> bottom, top;
  for (std::uint32_t i = 0; i < n; ++i) {
    bottom.push_back(n - 1 - i);
    top.push_back(n + i);
    s.f.push_back({i, (i + 1) % n, (i + 1) % n + n, i + n});
  }
  s.f.push_back(bottom);
  s.f.push_back(top);
  return s;
}

TEST_F(SurfaceReader, random_star_shaped_polygons_give_closed_prisms) {
  // Star-shaped polygons with random radii (mostly non-convex): the ear-clipped caps must make
  // closed, non-degenerate, non-self-intersecting prisms.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.2, 1.0), jitter(-0.4, 0.4);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 5 + trial % 30;
    std::vector<std::array<double, 2>> base;
    for (int k = 0; k < n; ++k) {
      const double a = (k + 0.5 + jitter(rng)) * 2 * 3.14159265358979323846 / n;
      const double r = radius(rng);
      base.push_back({r * std::cos(a), r * std::sin(a)});
    }
    const Shape s = prism(base);
    const TriangleSurface m = read_surface(write("star.off", off(s)));
    ASSERT_EQ(m.triangles.size(), 2 * std::size_t(n) + 2 * std::size_t(n - 2)) << trial;
    EXPECT_NO_THROW(check_closed_surface(m)) << trial;
  }
}

TEST_F(SurfaceReader, polygons_with_collinear_corners_get_no_degenerate_triangles) {
  // A unit box whose top is an octagon through the midpoints of its edges and whose sides are
  // pentagons through those midpoints: convex, but with straight angles.
  Shape s;
  const std::vector<std::array<double, 2>> ring = {{0, 0},   {0.5, 0}, {1, 0},   {1, 0.5},
                                                   {1, 1},   {0.5, 1}, {0, 1},   {0, 0.5}};
  for (const auto& p : ring) s.v.push_back({p[0], p[1], 1});  // 0..7: top ring
  for (int k = 0; k < 8; k += 2) s.v.push_back({ring[k][0], ring[k][1], 0});  // 8..11: bottom
  s.f.push_back({0, 1, 2, 3, 4, 5, 6, 7});
  s.f.push_back({8, 11, 10, 9});
  for (std::uint32_t k = 0; k < 4; ++k) {
    const std::uint32_t a = 2 * k, b = (2 * k + 2) % 8;
    s.f.push_back({8 + k, 8 + (k + 1) % 4, b, a + 1, a});
  }
  const TriangleSurface m = read_surface(write("mid.obj", obj(s)));
  EXPECT_EQ(m.triangles.size(), 6u + 2u + 4u * 3u);
  EXPECT_NO_THROW(check_closed_surface(m));
}

TEST_F(SurfaceReader, convex_polygons_are_fanned_from_their_first_corner) {
  // A hexagonal prism in OBJ: 4 + 4 + 12 triangles, fans exactly.
  Shape s;
  for (double z : {0.0, 1.0})
    for (int k = 0; k < 6; ++k) {
      const double a = k * 3.14159265358979323846 / 3;
      s.v.push_back({std::cos(a), std::sin(a), z});
    }
  s.f.push_back({5, 4, 3, 2, 1, 0});
  s.f.push_back({6, 7, 8, 9, 10, 11});
  for (std::uint32_t i = 0; i < 6; ++i) s.f.push_back({i, (i + 1) % 6, (i + 1) % 6 + 6, i + 6});
  expect_indexed("hex.obj", obj(s), s);
}

// ---------------------------------------------------------------------------------------------
// Errors: the file as a whole

TEST_F(SurfaceReader, unknown_extension_is_a_parameter_error_before_opening) {
  try {
    read_surface(path("missing.xyz"));
    ADD_FAILURE() << "no exception";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown extension '.xyz'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(".off, .obj, .stl, .ply, .smesh, .poly or .msh"), std::string::npos) << msg;
  }
  EXPECT_THROW(read_surface(path("noextension")), ParameterError);
}

TEST_F(SurfaceReader, missing_file_is_an_io_error) {
  for (const char* name : {"none.off", "none.obj", "none.stl", "none.ply"})
    expect_error<IoError>(path(name), {"cannot open"});
}

TEST_F(SurfaceReader, empty_files_are_input_errors) {
  for (const char* name : {"e.off", "e.obj", "e.stl", "e.ply"}) {
    expect_error<InputError>(write(name, ""), {"empty"});
    expect_error<InputError>(write(name, " \n\n\t\n"), {"empty"});
  }
  expect_error<InputError>(write("c.off", "# nothing\n\n"), {"empty"});
  expect_error<InputError>(write("c.obj", "# nothing\n"), {"empty"});
}

TEST_F(SurfaceReader, files_without_triangles_are_input_errors) {
  expect_error<InputError>(write("nf.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"),
                           {"no triangles", "3 vertices and no faces"});
  expect_error<InputError>(write("nf.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"),
                           {"no triangles", "2 vertices and no faces"});
  expect_error<InputError>(write("nf.stl", "solid x\nendsolid x\n"),
                           {"no triangles", "1 solid and no facets"});
  std::string bin(80, ' ');
  put(bin, std::uint32_t{0});
  expect_error<InputError>(write("nb.stl", bin), {"no triangles"});
  expect_error<InputError>(
      write("nf.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 0\n"
                      "property list uchar int vertex_indices\nend_header\n0 0 0\n"),
      {"no triangles", "1 vertex and no faces"});
}

// ---------------------------------------------------------------------------------------------
// Errors: OFF

TEST_F(SurfaceReader, off_errors_name_line_and_element) {
  const std::string v4 = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  expect_parse_error(write("a.off", "PFF\n4 1 0\n"), 1, {"OFF header keyword", "'PFF'"});
  expect_parse_error(write("b.off", "OFF\n"), 1, {"end of file", "counts"});
  expect_parse_error(write("c.off", "OFF\n4\n"), 2, {"expected the counts", "1 field"});
  expect_parse_error(write("e.off", "OFF BINARY\n"), 1, {"binary OFF is not supported"});
  expect_parse_error(write("f.off", "4OFF\n4 1 0\n"), 1, {"'4OFF'", "not supported"});
  expect_parse_error(write("f2.off", "nOFF\n3\n"), 1, {"'nOFF'", "not supported"});
  expect_parse_error(write("d.off", "OFF\n4 -1 0\n"), 2, {"number of faces", "'-1'"});
  expect_parse_error(write("g.off", "OFF\n4 1 0\n0 0 0\n1 0\n"), 4,
                     {"vertex 1", "at least 3 fields", "found 2"});
  expect_parse_error(write("h.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 x 0\n"), 5,
                     {"vertex 2: y coordinate 'x' is not a number"});
  expect_parse_error(write("i.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 nan\n0 0 1\n"), 5,
                     {"vertex 2: z coordinate 'nan' is not finite"});
  expect_parse_error(write("j.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n-inf 0 1\n"), 6,
                     {"vertex 3: x coordinate '-inf' is not finite"});
  expect_parse_error(write("k.off", "OFF\n4 2 0\n" + v4 + "3 0 1 2\n3 0 1 9\n"), 8,
                     {"face 1 references vertex 9, which does not exist",
                      "vertices are numbered 0..3"});
  expect_parse_error(write("l.off", "OFF\n4 1 0\n" + v4 + "3 0 -1 2\n"), 7,
                     {"face 0 references vertex -1"});
  expect_parse_error(write("m.off", "OFF\n4 1 0\n" + v4 + "2 0 1\n"), 7,
                     {"face 0 has 2 corners; a face needs at least 3"});
  expect_parse_error(write("n.off", "OFF\n4 1 0\n" + v4 + "4 0 1 2\n"), 7,
                     {"face 0: expected 4 vertex indices", "found 3"});
  expect_parse_error(write("o.off", "OFF\n4 1 0\n" + v4 + "3 0 1.5 2\n"), 7,
                     {"face 0: vertex index '1.5' is not an integer"});
  expect_parse_error(write("p.off", "OFF\n4 2 0\n" + v4 + "3 0 1 2\n"), 7,
                     {"unexpected end of file", "expected face 1", "announces 4 vertices and 2 "
                                                                   "faces"});
  expect_parse_error(write("q.off", "OFF\n5 1 0\n" + v4), 6,
                     {"unexpected end of file", "expected vertex 4"});
  expect_parse_error(write("r.off", "OFF\n4 1 0\n" + v4 + "3 0 1 2\n3 0 2 3\n"), 8,
                     {"unexpected content after the 1 face", "more faces than announced"});
}

// ---------------------------------------------------------------------------------------------
// Errors: OBJ

TEST_F(SurfaceReader, obj_errors_name_line_and_element) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_parse_error(write("a.obj", "v 0 0 0\nv 1 0\n"), 2,
                     {"vertex 2: expected at least 3 coordinates", "found 2"});
  expect_parse_error(write("b.obj", "v 0 0 0\n\nv 1 nan 0\n"), 3,
                     {"vertex 2: y coordinate 'nan' is not finite"});
  expect_parse_error(write("c.obj", v3 + "f 1 2 4\n"), 4,
                     {"references vertex 4, which does not exist", "numbered 1..3"});
  expect_parse_error(write("d.obj", v3 + "f 0 1 2\n"), 4,
                     {"face 1: vertex number 0 does not exist", "from 1"});
  expect_parse_error(write("e.obj", v3 + "f -1 -2 -4\n"), 4,
                     {"face 1 references vertex -4 (relative)", "only 3 vertices are defined"});
  expect_parse_error(write("f.obj", v3 + "f 1 2 3\nf 1 2\n"), 5,
                     {"face 2 has 2 corners; a face needs at least 3"});
  expect_parse_error(write("g.obj", v3 + "f 1 a/1 3\n"), 4,
                     {"face 1: corner 'a/1' does not start with an integer"});
  // A forward reference that never gets its vertex: reported at the face's line.
  expect_parse_error(write("h.obj", "f 1 2 5\n" + v3 + "v 0 0 1\n"), 1,
                     {"references vertex 5", "numbered 1..4"});
}

// ---------------------------------------------------------------------------------------------
// Errors: STL

TEST_F(SurfaceReader, ascii_stl_errors_name_line_and_facet) {
  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\n";
  expect_parse_error(write("a.stl", "solid s\n" + facet +
                                        "facet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                        "vertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"),
                     14, {"facet 1 has more than 3 vertices"});
  expect_parse_error(write("b.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                    "vertex 1 0 0\nendloop\n"),
                     6, {"facet 0 has 2 vertices; STL facets are triangles"});
  expect_parse_error(write("c.stl", "solid s\n" + facet +
                                        "facet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                        "vertex 1 0 inf\n"),
                     12, {"facet 1, vertex 2: z coordinate 'inf' is not finite"});
  expect_parse_error(write("d.stl", "solid s\n" + facet), 8,
                     {"unexpected end of file inside solid 's' (line 1)", "'endsolid'"});
  expect_parse_error(write("e.stl", "solid s\nfacet normal 0 0 1\nvertex 0 0 0\n"), 3,
                     {"unexpected 'vertex'", "expected 'outer loop'"});
  expect_parse_error(write("f.stl", "solid s\n" + facet + "solid t\n"), 9,
                     {"'solid' inside solid 's'", "missing 'endsolid'"});
  expect_parse_error(write("g.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n"), 4,
                     {"facet 0, vertex 1: expected 'vertex x y z'"});
}

TEST_F(SurfaceReader, binary_stl_errors_name_the_facet) {
  std::string c = stl_binary(cube());
  expect_parse_error(write("trunc.stl", c.substr(0, c.size() - 7)), 0,
                     {"binary STL", "announces 12 facets (684 bytes)", "has 677 bytes"});
  expect_parse_error(write("short.stl", "not an stl"), 0,
                     {"neither ascii STL", "shorter than the 84-byte header"});
  const float nan = std::nanf("");
  std::memcpy(c.data() + 84 + 50 * 3 + 12 + 12 * 1 + 4, &nan, 4);  // facet 3, vertex 2, y
  expect_parse_error(write("nan.stl", c), 0,
                     {"facet 3, vertex 2: a coordinate is not finite", "nan", "byte 258"});
}

// ---------------------------------------------------------------------------------------------
// Errors: PLY

TEST_F(SurfaceReader, ply_header_errors) {
  const std::string xyz_props = "property float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  expect_parse_error(write("a.ply", "pl\n"), 1, {"bad PLY header", "first line must be 'ply'"});
  expect_parse_error(write("b.ply", "ply\nformat text 1.0\n"), 2, {"unknown format 'text'"});
  expect_parse_error(write("c.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz_props),
                     6, {"no end_header"});
  expect_parse_error(write("d.ply", "ply\nformat ascii 1.0\n" + face + "end_header\n"), 5,
                     {"no vertex element"});
  expect_parse_error(
      write("e.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz_props + "end_header\n"),
      7, {"no face (or tristrips) element"});
  expect_parse_error(write("f.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                    "property float y\n" + face + "end_header\n"),
                     3, {"lacks an x, y or z property"});
  expect_parse_error(write("g.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz_props +
                                        "element face 1\nproperty list uchar float "
                                        "vertex_indices\nend_header\n"),
                     8, {"non-integer item type 'float'"});
  expect_parse_error(write("h.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz_props +
                                        "element face 1\nproperty int flags\nend_header\n"),
                     7, {"face element has no 'vertex_indices'"});
  expect_parse_error(write("i.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty quad x\n"),
                     4, {"unknown property type 'quad'"});
  expect_parse_error(write("j.ply", "ply\nformat ascii 1.0\nfoo\n"), 3,
                     {"unknown keyword 'foo'"});
}

TEST_F(SurfaceReader, ply_ascii_data_errors_name_line_and_element) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "property int tag\nend_header\n";  // data starts at line 11
  expect_parse_error(write("a.ply", head + "0 0 0\n1 0 nan\n"), 12,
                     {"vertex 1: z coordinate 'nan' is not finite"});
  expect_parse_error(write("b.ply", head + "0 0 0\n1 0\n"), 12,
                     {"vertex 1: too few values", "'z' is missing"});
  expect_parse_error(write("c.ply", head + "0 0 0\n1 0 0 7\n"), 12,
                     {"vertex 1: too many values", "expected 3, found 4"});
  expect_parse_error(write("d.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3 5\n"), 14,
                     {"face 0 references vertex 3, which does not exist",
                      "vertices are numbered 0..2"});
  expect_parse_error(write("e.ply", head + "0 0 0\n1 0 0\n0 1 0\n2 0 1 5\n"), 14,
                     {"face 0 has 2 corners"});
  expect_parse_error(write("f.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1.5\n"), 14,
                     {"face 0: the tag 1.5 is not an integer"});
  expect_parse_error(write("g.ply", head + "0 0 0\n1 0 0\n"), 12,
                     {"unexpected end of file: expected vertex 2", "announces 3 vertex elements"});
  expect_parse_error(write("h.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0\n3 0 1 2 0\n"), 15,
                     {"unexpected content after the last element"});
  expect_parse_error(write("i.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 x 2 0\n"), 14,
                     {"face 0: vertex index 'x' is not an integer"});
}

TEST_F(SurfaceReader, ply_binary_data_errors_name_the_element) {
  const std::string c = ply_binary(cube(), true);
  expect_parse_error(write("trunc.ply", c.substr(0, c.size() - 3)), 0,
                     {"truncated binary data", "face 5", "announces 6 face elements"});
  std::string n = ply_binary(tetrahedron(), false);
  const std::size_t body = n.find("end_header\n") + 11;
  const float inf = INFINITY;
  std::memcpy(n.data() + body + 13 * 2 + 4, &inf, 4);  // vertex 2 (13 bytes each), y
  expect_parse_error(write("inf.ply", n), 0, {"vertex 2: y coordinate inf is not finite"});
  std::string r = ply_binary(tetrahedron(), false);
  r[r.size() - 4] = 9;  // face 3's last index, a little-endian int 3, becomes 9
  expect_parse_error(write("range.ply", r), 0,
                     {"face 3 references vertex 9, which does not exist"});
}

// ---------------------------------------------------------------------------------------------
// The corpus against CGAL's readers (CGAL::IO::read_polygon_soup)

TEST(SurfaceReaderCorpus, agrees_with_cgal_polygon_soup_readers) {
  const auto root = std::filesystem::path(treemesh::testing::shared_dir()) / "corpus";
  if (!std::filesystem::is_directory(root / "surfaces")) GTEST_SKIP() << "no corpus at " << root;
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  std::size_t compared = 0;
  for (const char* sub : {"surfaces", "bad"})
    for (const auto& entry : std::filesystem::directory_iterator(root / sub)) {
      const std::string file = entry.path().string();
      if (entry.path().filename() == "brain.ply") continue;  // tristrips: CGAL reads no faces
      SCOPED_TRACE(file);
      std::vector<Point> points;
      std::vector<std::vector<std::size_t>> polygons;
      ASSERT_TRUE(CGAL::IO::read_polygon_soup(file, points, polygons,
                                              CGAL::parameters::verbose(false)));
      const TriangleSurface s = read_surface(file);
      ASSERT_EQ(s.vertices.size(), points.size());
      for (std::size_t i = 0; i < points.size(); ++i)
        ASSERT_EQ(s.vertices[i], (Vec<3>{points[i].x(), points[i].y(), points[i].z()})) << i;
      // Polygon k becomes the next size - 2 triangles, on its corners (the same triangle for a
      // triangle).
      std::size_t t = 0;
      for (const auto& poly : polygons) {
        ASSERT_LE(t + poly.size() - 2, s.triangles.size());
        if (poly.size() == 3) {
          EXPECT_EQ(s.triangles[t], (Tri{std::uint32_t(poly[0]), std::uint32_t(poly[1]),
                                         std::uint32_t(poly[2])}));
        }
        for (std::size_t k = 0; k + 2 < poly.size(); ++k, ++t)
          for (auto v : s.triangles[t])
            EXPECT_NE(std::find(poly.begin(), poly.end(), v), poly.end()) << t;
      }
      EXPECT_EQ(t, s.triangles.size());
      ++compared;
    }
  EXPECT_GE(compared, 30u);
}

}  // namespace
