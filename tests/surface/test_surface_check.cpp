// Tests of treemesh::mesh::check_closed_surface and components: surfaces that pass (inward,
// nested, several components, pinched vertex, unreferenced vertices), every defect in the
// documented order with its message, and the corpus (../shared/corpus): every file in
// surfaces/ reads and passes, every file in bad/ gives a surface or an InputError naming the
// defect, each within a few seconds. The corpus tests skip when the corpus is not there.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "support/paths.h"
#include "support/time_scale.h"
#include "treemesh/core/error.h"
#include "treemesh/geometry/surface.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/surface/surface_check.h"

namespace {

using treemesh::InputError;
using treemesh::Vec;
using treemesh::io::read_surface;
using treemesh::mesh::check_closed_surface;
using treemesh::mesh::components;
using treemesh::mesh::TriangleSurface;
using Tri = std::array<std::uint32_t, 3>;

// ---------------------------------------------------------------------------------------------
// Surfaces built in code

/// Appends a tetrahedron on four new vertices, faces outward when its vertices are positively
/// oriented (inward otherwise); returns the index of its first vertex.
std::uint32_t add_tet(TriangleSurface& s, const std::array<Vec<3>, 4>& v) {
  const auto b = static_cast<std::uint32_t>(s.vertices.size());
  for (const auto& p : v) s.vertices.push_back(p);
  for (const Tri& t : {Tri{0, 2, 1}, Tri{0, 1, 3}, Tri{0, 3, 2}, Tri{1, 2, 3}})
    s.triangles.push_back({b + t[0], b + t[1], b + t[2]});
  return b;
}

std::array<Vec<3>, 4> unit_tet(double dx = 0, double dy = 0, double dz = 0, double size = 1) {
  return {{{dx, dy, dz}, {dx + size, dy, dz}, {dx, dy + size, dz}, {dx, dy, dz + size}}};
}

TriangleSurface tet() {
  TriangleSurface s;
  add_tet(s, unit_tet());
  return s;
}

/// An axis-aligned box [lo, hi]^3 as 12 triangles (outward), appended to s.
void add_box(TriangleSurface& s, double lo, double hi) {
  const auto b = static_cast<std::uint32_t>(s.vertices.size());
  for (int i = 0; i < 8; ++i)
    s.vertices.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.triangles.push_back({b + q[0], b + q[1], b + q[2]});
    s.triangles.push_back({b + q[0], b + q[2], b + q[3]});
  }
}

void flip_all(TriangleSurface& s) {
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
}

/// Expects check_closed_surface(s) to throw an InputError whose message contains every word.
std::string expect_defect(const TriangleSurface& s, std::initializer_list<std::string> words) {
  try {
    check_closed_surface(s);
    ADD_FAILURE() << "no defect reported";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& w : words)
      EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    return msg;
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// What passes

TEST(SurfaceCheck, closed_tetrahedron_and_box_pass) {
  EXPECT_NO_THROW(check_closed_surface(tet()));
  TriangleSurface b;
  add_box(b, 0, 1);
  EXPECT_NO_THROW(check_closed_surface(b));
}

TEST(SurfaceCheck, inward_orientation_is_not_a_defect) {
  TriangleSurface s = tet();
  flip_all(s);
  EXPECT_NO_THROW(check_closed_surface(s));
}

TEST(SurfaceCheck, several_components_nested_or_apart_in_any_orientation_pass) {
  TriangleSurface s;
  add_box(s, 0, 10);
  add_box(s, 2, 4);  // a cavity, outward as well
  add_tet(s, unit_tet(5, 5, 5));
  TriangleSurface inner;
  add_box(inner, 6, 7);
  flip_all(inner);
  const auto offset = static_cast<std::uint32_t>(s.vertices.size());
  for (const auto& p : inner.vertices) s.vertices.push_back(p);
  for (const auto& t : inner.triangles)
    s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  EXPECT_NO_THROW(check_closed_surface(s));
  const auto c = components(s);
  ASSERT_EQ(c.size(), s.triangles.size());
  EXPECT_EQ(c.front(), 0);
  EXPECT_EQ(c[12], 1);
  EXPECT_EQ(c[24], 2);
  EXPECT_EQ(c.back(), 3);
}

TEST(SurfaceCheck, a_pinched_vertex_is_accepted) {
  // Two tetrahedra sharing only vertex 0 (apex to apex).
  TriangleSurface s = tet();
  s.vertices.push_back({-1, 0, 0});
  s.vertices.push_back({0, -1, 0});
  s.vertices.push_back({0, 0, -1});
  for (const Tri& t : {Tri{0, 4, 5}, Tri{0, 6, 4}, Tri{0, 5, 6}, Tri{4, 6, 5}})
    s.triangles.push_back(t);
  EXPECT_NO_THROW(check_closed_surface(s));
  const auto c = components(s);
  EXPECT_EQ(c, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1}));  // a vertex does not connect
}

TEST(SurfaceCheck, unreferenced_vertices_are_ignored) {
  TriangleSurface s = tet();
  s.vertices.push_back({0, 0, 0});  // a duplicate of vertex 0, unused
  s.vertices.push_back({std::numeric_limits<double>::quiet_NaN(), 0, 0});  // unused
  EXPECT_NO_THROW(check_closed_surface(s));
}

TEST(SurfaceCheck, components_follow_shared_edges_in_first_triangle_order) {
  TriangleSurface s;
  add_tet(s, unit_tet(5, 0, 0));
  add_tet(s, unit_tet());
  std::swap(s.triangles[1], s.triangles[4]);
  EXPECT_EQ(components(s), (std::vector<int>{0, 1, 0, 0, 0, 1, 1, 1}));
  // A non-manifold edge still connects all its triangles.
  TriangleSurface b;
  add_tet(b, unit_tet());
  b.vertices.push_back({1, 1, -1});
  b.vertices.push_back({1, 0, -1});
  for (const Tri& t : {Tri{0, 1, 4}, Tri{1, 0, 5}, Tri{0, 4, 5}, Tri{1, 5, 4}})
    b.triangles.push_back(t);
  EXPECT_EQ(components(b), std::vector<int>(8, 0));
  TriangleSurface bad = tet();
  bad.triangles[2][1] = 9;
  EXPECT_THROW(components(bad), InputError);
}

// ---------------------------------------------------------------------------------------------
// Defects, in order

TEST(SurfaceCheck, empty_bad_indices_and_non_finite_coordinates) {
  TriangleSurface e;
  e.source = "e.off";
  expect_defect(e, {"e.off: ", "the surface has no triangles"});
  TriangleSurface s = tet();
  s.triangles[2][1] = 7;
  expect_defect(s, {"triangle 2 = (0, 7, 2) references vertex 7, which does not exist",
                    "numbered 0..3"});
  TriangleSurface n = tet();
  n.vertices[3][1] = std::numeric_limits<double>::infinity();
  expect_defect(n, {"vertex 3 has a non-finite coordinate (0, inf, 1)", "triangle 1"});
}

TEST(SurfaceCheck, degenerate_triangles) {
  TriangleSurface s = tet();
  s.source = "t.obj";
  s.triangles[1] = {0, 1, 1};
  expect_defect(s, {"t.obj: degenerate triangle 1 = (0, 1, 1): vertex 1 appears twice"});

  TriangleSurface c = tet();
  c.vertices[3] = {0.5, 0.5, 0};  // on the bottom face's hypotenuse: (1, 2, 3) is flat
  expect_defect(c, {"degenerate triangle 3 = (1, 2, 3) has zero area", "collinear",
                    "(1, 0, 0), (0, 1, 0), (0.5, 0.5, 0)"});
  // Exact, not a tolerance: a tetrahedron 1e-300 thick is a valid closed surface.
  TriangleSurface x = tet();
  x.vertices[3] = {0.5, 0.5, 1e-300};
  EXPECT_NO_THROW(check_closed_surface(x));

  TriangleSurface d = tet();
  d.vertices[3] = d.vertices[1];
  expect_defect(d, {"degenerate triangle 1 = (0, 1, 3) has zero area: vertices 1 and 3 are at "
                    "the same point (1, 0, 0)", "weld"});
}

TEST(SurfaceCheck, referenced_duplicate_vertices_suggest_welding) {
  TriangleSurface s = tet();
  s.vertices.push_back(s.vertices[2]);  // vertex 4 = vertex 2
  s.triangles[3] = {1, 4, 3};
  expect_defect(s, {"duplicate vertices 2 and 4 are both at (0, 1, 0)", "2 by triangle 0",
                    "4 by triangle 3", "weld vertices with identical coordinates"});
}

TEST(SurfaceCheck, open_boundary_edges_are_holes) {
  TriangleSurface s = tet();
  s.source = "open.off";
  s.triangles.erase(s.triangles.begin() + 1);  // drop (0, 1, 3)
  expect_defect(s, {"open.off: edge (0, 1) belongs to one triangle only: the surface has a hole",
                    "triangle 0 = (0, 2, 1)", "3 boundary edges in all"});
}

TEST(SurfaceCheck, non_manifold_edges) {
  // Two tetrahedra sharing edge (0, 1): four triangles on it.
  TriangleSurface s = tet();
  s.vertices.push_back({1, 1, -1});
  s.vertices.push_back({1, 0, -1});
  for (const Tri& t : {Tri{0, 1, 4}, Tri{1, 0, 5}, Tri{0, 4, 5}, Tri{1, 5, 4}})
    s.triangles.push_back(t);
  expect_defect(s, {"non-manifold edge (0, 1)", "shared by 4 triangles (0, 1, 4, 5)",
                    "exactly two triangles on every edge"});
}

TEST(SurfaceCheck, inconsistent_orientation_within_a_component) {
  TriangleSurface s = tet();
  std::swap(s.triangles[2][1], s.triangles[2][2]);  // (0, 3, 2) -> (0, 2, 3)
  expect_defect(s, {"inconsistent orientation: triangle 0 = (0, 2, 1) and triangle 2 = (0, 2, 3)",
                    "both traverse edge (0, 2) from vertex 0 to vertex 2", "flipped"});
}

TEST(SurfaceCheck, interpenetrating_components_intersect) {
  TriangleSurface s = tet();
  add_tet(s, unit_tet(0.25, 0.25, 0.25));
  expect_defect(s, {"self-intersection: triangles", "intersect"});
}

TEST(SurfaceCheck, touching_counts_as_intersection) {
  // A second tetrahedron whose vertex lies exactly on the first one's slanted face.
  TriangleSurface s = tet();
  add_tet(s, {{{0.25, 0.25, 0.5}, {1, 1, 1}, {2, 1, 1}, {1, 2, 1}}});
  expect_defect(s, {"self-intersection: triangles 3 and ", "triangle 3 = (1, 2, 3)"});
}

TEST(SurfaceCheck, triangles_sharing_a_vertex_that_cross) {
  // Two tetrahedra sharing vertex 0; the second, small, pokes through the first one's bottom
  // face (z = 0) next to vertex 0: every intersecting pair shares vertex 0.
  TriangleSurface s = tet();
  s.vertices.push_back({0.05, 0.05, -0.1});
  s.vertices.push_back({0.06, 0.02, 0.2});
  s.vertices.push_back({0.02, 0.06, 0.2});
  for (const Tri& t : {Tri{0, 5, 4}, Tri{0, 4, 6}, Tri{0, 6, 5}, Tri{4, 5, 6}})
    s.triangles.push_back(t);
  expect_defect(s, {"self-intersection: triangles 0 and 4 intersect"});
}

TEST(SurfaceCheck, coplanar_triangles_folding_over_a_shared_edge) {
  // A flat tetrahedron: vertex 3 inside the triangle 0 1 2, all in z = 0. Every face is a
  // proper triangle, every edge has two faces traversed oppositely, yet it folds onto itself.
  TriangleSurface s;
  add_tet(s, {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {1, 1, 0}}});
  expect_defect(s, {"self-intersection: triangles 0 and 1 intersect"});
}

TEST(SurfaceCheck, two_triangles_with_the_same_vertices_intersect) {
  TriangleSurface s = tet();
  s.vertices.push_back({5, 0, 0});
  s.vertices.push_back({6, 0, 0});
  s.vertices.push_back({5, 1, 0});
  s.triangles.push_back({4, 5, 6});
  s.triangles.push_back({4, 6, 5});  // a flat pillow: closed, oriented, but doubly covered
  expect_defect(s, {"self-intersection: triangles 4 and 5 intersect"});
}

TEST(SurfaceCheck, defects_are_reported_in_the_documented_order) {
  // A hole and a degenerate triangle: the degenerate one comes first.
  TriangleSurface s = tet();
  s.triangles.pop_back();
  s.triangles.push_back({1, 2, 2});
  expect_defect(s, {"degenerate"});
  // A hole and a non-manifold edge: the hole first.
  TriangleSurface h = tet();
  h.triangles.push_back({0, 1, 2});
  h.triangles.push_back({0, 2, 1});
  h.triangles.erase(h.triangles.begin() + 3);
  expect_defect(h, {"the surface has a hole"});
}

// ---------------------------------------------------------------------------------------------
// The corpus

std::filesystem::path corpus_dir(const char* sub) {
  return std::filesystem::path(treemesh::testing::shared_dir()) / "corpus" / sub;
}

std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> f;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) f.push_back(e.path());
  std::sort(f.begin(), f.end());
  return f;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Signed volume (positive for outward normals).
double volume(const TriangleSurface& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    const auto& a = s.vertices[t[0]];
    const auto& b = s.vertices[t[1]];
    const auto& c = s.vertices[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

TEST(SurfaceCorpus, every_surface_reads_and_is_closed) {
  const auto dir = corpus_dir("surfaces");
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no corpus at " << dir;
  std::map<std::string, TriangleSurface> read;
  for (const auto& p : files_in(dir)) {
    if (p.extension() == ".md") continue;
    SCOPED_TRACE(p.string());
    const auto t0 = std::chrono::steady_clock::now();
    try {
      TriangleSurface s = read_surface(p.string());
      check_closed_surface(s);
      read[p.filename().string()] = std::move(s);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
    EXPECT_LT(seconds_since(t0), 3.0 * treemesh::testing::time_scale);
  }
  EXPECT_GE(read.size(), 20u);
  // Counts from the corpus README (T after triangulating polygons; STL welded).
  const std::map<std::string, std::array<std::size_t, 2>> counts = {
      {"sphere.off", {162, 320}},    {"sphere.stl", {162, 320}},
      {"sphere.ply", {162, 320}},    {"cube.off", {8, 12}},
      {"double-torus-example.off", {231, 466}}, {"screwdriver.ply", {6789, 13574}},
      {"decimated-max.obj", {5272, 10540}},     {"knot2.off", {5760, 11520}}};
  for (const auto& [name, vt] : counts) {
    if (!read.count(name)) continue;
    EXPECT_EQ(read[name].vertices.size(), vt[0]) << name;
    EXPECT_EQ(read[name].triangles.size(), vt[1]) << name;
  }
  if (read.count("knot2.off")) {  // two components, no groups: tags 0 and 1
    const auto& tags = read["knot2.off"].triangle_tag;
    EXPECT_EQ(*std::max_element(tags.begin(), tags.end()), 1);
  }
  if (read.count("casting.off")) {
    EXPECT_LT(volume(read["casting.off"]), 0);  // inward, and it passes
  }
  if (read.count("bunny.off")) {
    EXPECT_GT(volume(read["bunny.off"]), 0);
  }
}

TEST(SurfaceCorpus, bad_files_give_a_surface_or_name_the_defect) {
  const auto dir = corpus_dir("bad");
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no corpus at " << dir;
  // What each file gives: "" = a valid surface, else a phrase of the InputError.
  const std::map<std::string, std::string> expected = {
      {"block.off", "self-intersection"},
      {"boeing.off", "duplicate vertices"},
      {"brain.ply", "duplicate vertices"},
      {"bunny10k.ply", "the surface has a hole"},
      {"camelhead.off", "the surface has a hole"},
      {"conrod.stl", "non-manifold edge"},
      {"cow.off", "duplicate vertices"},
      {"cube-ouvert.off", "the surface has a hole"},
      {"cubes.off", "non-manifold edge"},
      {"degtri_four.off", "degenerate triangle"},
      {"fused_vertices.off", "degenerate triangle"},
      {"many_small_holes.ply", "the surface has a hole"},
      {"mpi.off", ""},  // ear clipping makes it valid (a fan would cross itself)
      {"non_manif_hole.ply", "the surface has a hole"},
      {"non_manifold_face_graph.off", "duplicate vertices"},
      {"truck.obj", "the surface has a hole"},
  };
  std::size_t seen = 0;
  for (const auto& p : files_in(dir)) {
    const std::string name = p.filename().string();
    SCOPED_TRACE(name);
    const auto t0 = std::chrono::steady_clock::now();
    std::string outcome;
    try {
      check_closed_surface(read_surface(p.string()));
    } catch (const InputError& e) {
      outcome = e.what();
      EXPECT_EQ(outcome.rfind(p.string() + ":", 0), 0u) << outcome;  // names the file
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
      continue;
    }
    EXPECT_LT(seconds_since(t0), 3.0 * treemesh::testing::time_scale);
    const auto it = expected.find(name);
    if (it == expected.end()) {  // a file added to the corpus later: any clean outcome
      continue;
    }
    ++seen;
    if (it->second.empty())
      EXPECT_EQ(outcome, "");
    else
      EXPECT_NE(outcome.find(it->second), std::string::npos)
          << "expected '" << it->second << "', got: " << outcome;
  }
  EXPECT_EQ(seen, expected.size());
}

}  // namespace
