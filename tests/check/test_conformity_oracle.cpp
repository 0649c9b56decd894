// is_conforming (check/conformity.h) against a brute-force oracle on random perturbed tetrahedral
// grids, clean and with one defect each: a crack (coincident vertices), a vertex hanging in a face
// or in an edge (where the boundary surface stays closed, so the fast path must reject its
// certificate), an inverted tetrahedron, a duplicated tetrahedron, a face of three tetrahedra, and
// two overlapping grids (two boundary components, boxes nested: the search), and two grids apart
// (two components in boxes apart: the certificate), clean or with a hanging vertex. The oracle
// compares every vertex with every edge and face and counts faces in a std::map; the coordinates
// are multiples of 1/256 of size at most 16, so plain double arithmetic is exact here. The fast
// check must give the same verdict and name the same first violation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "treemesh/check/conformity.h"

namespace treemesh::mesh {
namespace {

using Tet = SimplexMesh<3>;
using V3 = Vec<3>;
using Key3 = std::array<std::uint32_t, 3>;
using Key2 = std::array<std::uint32_t, 2>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double orient(const V3& a, const V3& b, const V3& c, const V3& d) {
  return dot(sub(b, a), cross(sub(c, a), sub(d, a)));
}

/// An n^3 grid of unit cubes, 6 Kuhn tetrahedra each, every vertex moved by a random multiple of
/// 1/256 in [-4/256, 4/256] (keeps every tetrahedron positive), offset by `shift`.
Tet perturbed_grid(int n, std::mt19937& rng, V3 shift = {0, 0, 0}) {
  Tet m;
  std::uniform_int_distribution<int> jitter(-4, 4);
  auto id = [&](int i, int j, int k) { return std::uint32_t((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.vertices.push_back({i + shift[0] + jitter(rng) / 256.0,
                              j + shift[1] + jitter(rng) / 256.0,
                              k + shift[2] + jitter(rng) / 256.0});
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          Tet::Cell t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          if (orient(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]) < 0)
            std::swap(t[2], t[3]);
          m.cells.push_back(t);
          m.cell_region.push_back(0);
        }
  return m;
}

/// Faces by sorted key: the (cell, oriented face) pairs that use each.
std::map<Key3, std::vector<std::pair<std::uint32_t, Key3>>> face_map(const Tet& m) {
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::map<Key3, std::vector<std::pair<std::uint32_t, Key3>>> faces;
  for (std::uint32_t c = 0; c < m.cells.size(); ++c)
    for (const auto& f : kFace) {
      const Key3 o{m.cells[c][f[0]], m.cells[c][f[1]], m.cells[c][f[2]]};
      Key3 k = o;
      std::sort(k.begin(), k.end());
      faces[k].push_back({c, o});
    }
  return faces;
}

/// Even permutation of a sorted key (same orientation as the key).
bool even(const Key3& o) {
  int inversions = (o[0] > o[1]) + (o[0] > o[2]) + (o[1] > o[2]);
  return inversions % 2 == 0;
}

/// The boundary list: faces of one tetrahedron, as that tetrahedron orients them, marker 1.
void set_boundary(Tet& m) {
  m.boundary.clear();
  m.boundary_marker.clear();
  for (const auto& [k, users] : face_map(m))
    if (users.size() == 1) {
      m.boundary.push_back(users[0].second);
      m.boundary_marker.push_back(1);
    }
}

bool inside_edge(const V3& a, const V3& b, const V3& p) {
  const V3 n = cross(sub(b, a), sub(p, a));
  if (n[0] != 0 || n[1] != 0 || n[2] != 0) return false;
  const double t = dot(sub(p, a), sub(b, a));
  return t > 0 && t < dot(sub(b, a), sub(b, a));
}

bool inside_face(const V3& a, const V3& b, const V3& c, const V3& p) {
  if (orient(a, b, c, p) != 0) return false;
  const V3 n = cross(sub(b, a), sub(c, a));
  return dot(cross(sub(b, a), sub(p, a)), n) > 0 && dot(cross(sub(c, b), sub(p, b)), n) > 0 &&
         dot(cross(sub(a, c), sub(p, c)), n) > 0;
}

/// The oracle: the phrases the first violation's message must contain (checks 4-8 of
/// conformity.h, in that order), or nullopt when the mesh conforms.
std::optional<std::vector<std::string>> oracle(const Tet& m) {
  auto num = [](std::uint32_t x) { return std::to_string(x); };
  for (std::uint32_t c = 0; c < m.cells.size(); ++c) {
    const auto& t = m.cells[c];
    if (orient(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]) < 0)
      return std::vector<std::string>{"tetrahedron " + num(c) + " (", "negatively oriented"};
  }
  const auto faces = face_map(m);
  for (const auto& [k, users] : faces) {
    const std::string key = "(" + num(k[0]) + ", " + num(k[1]) + ", " + num(k[2]) + ")";
    if (users.size() > 2)
      return std::vector<std::string>{"face " + key, "is shared by " + num(users.size())};
    if (users.size() == 2 && even(users[0].second) == even(users[1].second))
      return std::vector<std::string>{
          "tetrahedra " + num(users[0].first) + " and " + num(users[1].first) + " share face",
          "same orientation"};
  }
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& t : m.cells)
    for (auto v : t) used[v] = 1;
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
    for (std::uint32_t w = 0; w < v; ++w)
      if (used[v] && used[w] && m.vertices[v] == m.vertices[w])
        return std::vector<std::string>{"vertices " + num(w) + " and " + num(v) + " coincide"};
  std::set<Key2> edges;
  for (const auto& [k, users] : faces)
    edges.insert({{k[0], k[1]}}), edges.insert({{k[0], k[2]}}), edges.insert({{k[1], k[2]}});
  for (const auto& e : edges)
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
      if (used[v] && inside_edge(m.vertices[e[0]], m.vertices[e[1]], m.vertices[v]))
        return std::vector<std::string>{"vertex " + num(v) + " (",
                                        "lies inside edge (" + num(e[0]) + ", " + num(e[1]) + ")"};
  for (const auto& [k, users] : faces)
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
      if (used[v] &&
          inside_face(m.vertices[k[0]], m.vertices[k[1]], m.vertices[k[2]], m.vertices[v]))
        return std::vector<std::string>{
            "vertex " + num(v) + " (",
            "lies inside face (" + num(k[0]) + ", " + num(k[1]) + ", " + num(k[2]) + ")"};
  return std::nullopt;  // checks 8-11 hold by construction of these meshes
}

/// The fast check and the oracle agree on `m` (with its boundary list derived).
void expect_agree(Tet m, const std::string& what) {
  set_boundary(m);
  const Validation fast = is_conforming(m);
  const auto expected = oracle(m);
  ASSERT_EQ(fast.ok, !expected.has_value()) << what << ": " << fast.message;
  if (!expected) return;
  for (const auto& phrase : *expected)
    EXPECT_NE(fast.message.find(phrase), std::string::npos)
        << what << ": '" << phrase << "' not in: " << fast.message;
}

/// The fast check and the oracle agree that `m` does not conform, the oracle's violation
/// containing `phrase`.
void expect_found(const Tet& m, const std::string& what, const std::string& phrase) {
  expect_agree(m, what);
  const auto expected = oracle(m);
  ASSERT_TRUE(expected.has_value()) << what;
  EXPECT_NE((*expected)[1].find(phrase), std::string::npos) << what;
}

/// A random interior face of the grid (shared by two tetrahedra): its key and the two users.
std::pair<Key3, std::vector<std::pair<std::uint32_t, Key3>>> random_interior_face(
    const Tet& m, std::mt19937& rng) {
  std::vector<std::pair<Key3, std::vector<std::pair<std::uint32_t, Key3>>>> interior;
  for (const auto& entry : face_map(m))
    if (entry.second.size() == 2) interior.push_back(entry);
  return interior[std::uniform_int_distribution<std::size_t>(0, interior.size() - 1)(rng)];
}

/// Splits cell c at p = (a + b + 2c) / 4 on its face f = (a, b, c) (oriented outward of c) into
/// three; the other cell on f keeps the whole face, so p hangs in it while the boundary stays
/// closed. The new cells get c's region.
void hang_in_face(Tet& m, std::uint32_t c, const Key3& f) {
  const auto& va = m.vertices[f[0]];
  const auto& vb = m.vertices[f[1]];
  const auto& vc = m.vertices[f[2]];
  const auto p = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({(va[0] + vb[0] + 2 * vc[0]) / 4, (va[1] + vb[1] + 2 * vc[1]) / 4,
                        (va[2] + vb[2] + 2 * vc[2]) / 4});
  std::uint32_t apex = 0;
  for (auto v : m.cells[c])
    if (std::find(f.begin(), f.end(), v) == f.end()) apex = v;
  // Outward face (f0, f1, f2) with the apex behind: (f0, f2, f1, apex) is positive.
  const int region = m.cell_region[c];
  m.cells[c] = {f[0], f[2], p, apex};
  m.cells.push_back({f[2], f[1], p, apex});
  m.cells.push_back({f[1], f[0], p, apex});
  m.cell_region.resize(m.cells.size(), region);
}

class ConformityOracle : public ::testing::TestWithParam<int> {
 protected:
  std::mt19937 rng{static_cast<unsigned>(GetParam())};
  int n() { return 2 + GetParam() % 3; }
};

TEST_P(ConformityOracle, perturbed_grids_conform) {
  Tet m = perturbed_grid(n(), rng);
  expect_agree(m, "clean grid");
  EXPECT_TRUE(oracle(m) == std::nullopt);
}

TEST_P(ConformityOracle, a_crack_of_coincident_vertices_is_found) {
  // The tetrahedra with a vertex above the plane z = 1 get copies of the plane's vertices.
  Tet m = perturbed_grid(n(), rng);
  const std::size_t nv = m.vertices.size();
  std::vector<std::uint32_t> copy(nv, 0xffffffffu);
  for (auto& t : m.cells) {
    bool above = false;
    for (auto v : t) above = above || m.vertices[v][2] > 1.5;
    if (!above) continue;
    for (auto& v : t)
      if (std::abs(m.vertices[v][2] - 1) < 0.1) {
        if (copy[v] == 0xffffffffu) {
          copy[v] = static_cast<std::uint32_t>(m.vertices.size());
          m.vertices.push_back(m.vertices[v]);
        }
        v = copy[v];
      }
  }
  expect_agree(m, "crack");
  EXPECT_TRUE(oracle(m).has_value());
}

TEST_P(ConformityOracle, a_vertex_hanging_in_a_face_is_found) {
  // One of the two tetrahedra on an interior face a b c is split at p = (a + b + 2c) / 4 into
  // three; the other keeps the whole face, so p hangs in it while the boundary stays closed.
  Tet m = perturbed_grid(n(), rng);
  const auto [key, users] = random_interior_face(m, rng);
  hang_in_face(m, users[0].first, users[0].second);
  expect_found(m, "hanging in a face", "inside face");
}

TEST_P(ConformityOracle, a_vertex_hanging_in_an_edge_is_found) {
  // One tetrahedron is split at the midpoint of one of its edges; the others around the edge
  // keep it whole.
  Tet m = perturbed_grid(n(), rng);
  const auto [key, users] = random_interior_face(m, rng);
  const std::uint32_t c = users[0].first;
  const auto t = m.cells[c];
  const auto mid = static_cast<std::uint32_t>(m.vertices.size());
  const auto& a = m.vertices[t[0]];
  const auto& b = m.vertices[t[1]];
  m.vertices.push_back({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});
  m.cells[c] = {mid, t[1], t[2], t[3]};
  m.cells.push_back({t[0], mid, t[2], t[3]});
  m.cell_region.resize(m.cells.size(), 0);
  expect_found(m, "hanging in an edge", "inside edge");
}

TEST_P(ConformityOracle, an_inverted_tetrahedron_is_found) {
  Tet m = perturbed_grid(n(), rng);
  auto& t = m.cells[std::uniform_int_distribution<std::size_t>(0, m.cells.size() - 1)(rng)];
  std::swap(t[0], t[1]);
  expect_agree(m, "inverted");
}

TEST_P(ConformityOracle, a_duplicated_tetrahedron_is_found) {
  Tet m = perturbed_grid(n(), rng);
  m.cells.push_back(
      m.cells[std::uniform_int_distribution<std::size_t>(0, m.cells.size() - 1)(rng)]);
  m.cell_region.push_back(0);
  expect_agree(m, "duplicate");
}

TEST_P(ConformityOracle, a_face_of_three_tetrahedra_is_found) {
  // A new tetrahedron on an interior face, its apex outside the grid.
  Tet m = perturbed_grid(n(), rng);
  const auto [key, users] = random_interior_face(m, rng);
  const auto e = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({-3, -2.5, -2});
  Tet::Cell t{key[0], key[1], key[2], e};
  if (orient(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]) < 0)
    std::swap(t[0], t[1]);
  m.cells.push_back(t);
  m.cell_region.push_back(0);
  expect_agree(m, "non-manifold face");
}

TEST_P(ConformityOracle, overlapping_grids_have_hanging_vertices) {
  // A second grid shifted by half a cell along x: its vertices lie on the edges of the first
  // (before the jitter, which is left out here). Two boundary components: the geometric search.
  std::mt19937 flat_rng(0);
  Tet m = perturbed_grid(n(), rng);
  for (auto& v : m.vertices)
    for (auto& x : v) x = std::round(x);
  Tet b = perturbed_grid(1, flat_rng, {0.5, 0, 0});
  for (auto& v : b.vertices)
    for (auto& x : v) x = std::round(2 * x) / 2;
  const auto off = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.cells) {
    for (auto& v : t) v += off;
    m.cells.push_back(t);
    m.cell_region.push_back(0);
  }
  expect_agree(m, "overlapping grids");
  EXPECT_TRUE(oracle(m).has_value());
}

/// Removes the cubes (i, j, k) of an n^3 perturbed grid (6 tetrahedra each, in the grid's order)
/// for which `gone(i, j, k)`, and the vertices no tetrahedron uses then.
template <class Gone>
void remove_cubes(Tet& m, int n, Gone gone) {
  Tet kept = m;
  kept.cells.clear();
  kept.cell_region.clear();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (!gone(i, j, k))
          for (int t = 0; t < 6; ++t) {
            const std::size_t c = ((std::size_t(k) * n + j) * n + i) * 6 + t;
            kept.cells.push_back(m.cells[c]);
            kept.cell_region.push_back(m.cell_region[c]);
          }
  std::vector<std::uint32_t> index(m.vertices.size(), 0xffffffffu);
  kept.vertices.clear();
  for (auto& t : kept.cells)
    for (auto& v : t) {
      if (index[v] == 0xffffffffu) {
        index[v] = static_cast<std::uint32_t>(kept.vertices.size());
        kept.vertices.push_back(m.vertices[v]);
      }
      v = index[v];
    }
  m = kept;
}

/// Appends `b` to `m`, scaled by `scale` and moved by `shift`.
void append(Tet& m, Tet b, double scale, V3 shift) {
  const auto off = static_cast<std::uint32_t>(m.vertices.size());
  for (const auto& v : b.vertices)
    m.vertices.push_back(
        {v[0] * scale + shift[0], v[1] * scale + shift[1], v[2] * scale + shift[2]});
  for (auto t : b.cells) {
    for (auto& v : t) v += off;
    m.cells.push_back(t);
    m.cell_region.push_back(1);
  }
}

/// `m` and a second perturbed grid beside it (x from n + 1 on: boxes apart), appended.

/// `m` and a second perturbed grid beside it (x from n + 1 on: boxes apart), appended.
Tet with_grid_beside(Tet m, int n, std::mt19937& rng) {
  append(m, perturbed_grid(2, rng), 1, {n + 1.0, 0.5, 0});
  return m;
}

TEST_P(ConformityOracle, two_grids_apart_conform) {
  // Two boundary components in boxes apart: the boundary certificate holds for both.
  const Tet m = with_grid_beside(perturbed_grid(n(), rng), n(), rng);
  expect_agree(m, "two grids apart");
  EXPECT_TRUE(oracle(m) == std::nullopt);
}

TEST_P(ConformityOracle, a_vertex_hanging_in_one_of_two_grids_apart_is_found) {
  // As a_vertex_hanging_in_a_face_is_found, in the first of two grids apart, or (odd seeds) in
  // the second: the certificate must not hold for either component.
  Tet m = with_grid_beside(perturbed_grid(n(), rng), n(), rng);
  const bool second = GetParam() % 2 == 1;
  const auto [key, users] = random_interior_face(m, rng);
  std::uint32_t c = users[0].first;
  Key3 f = users[0].second;
  if (second != (m.cell_region[c] == 1)) {
    // Another interior face, of the chosen grid.
    for (const auto& entry : face_map(m))
      if (entry.second.size() == 2 && (m.cell_region[entry.second[0].first] == 1) == second) {
        c = entry.second[0].first;
        f = entry.second[0].second;
        break;
      }
  }
  hang_in_face(m, c, f);
  expect_found(m, "hanging in a face of one of two grids", "inside face");
}

TEST_P(ConformityOracle, a_component_nested_inside_with_a_vertex_in_a_face_is_found) {
  // A lone small tetrahedron inside a cell t of the grid, one corner p inside t's face a b c:
  // p hangs in that face, while no boundary face meets another. Only the nesting (its box
  // inside the grid's) keeps the certificate from holding.
  Tet m = perturbed_grid(n(), rng);
  const auto [key, users] = random_interior_face(m, rng);
  const std::uint32_t t = users[0].first;
  const Key3 f = users[0].second;
  std::uint32_t apex = 0;
  for (auto v : m.cells[t])
    if (std::find(f.begin(), f.end(), v) == f.end()) apex = v;
  const V3 a = m.vertices[f[0]], b = m.vertices[f[1]], c = m.vertices[f[2]];
  const V3 top = m.vertices[apex];
  V3 p, q1, q2, q3;
  for (int i = 0; i < 3; ++i) {
    p[i] = (a[i] + b[i] + 2 * c[i]) / 4;
    q1[i] = p[i] + (top[i] - p[i]) / 4;
    q2[i] = p[i] + (top[i] - p[i]) / 8 + (a[i] - p[i]) / 8;
    q3[i] = p[i] + (top[i] - p[i]) / 8 + (b[i] - p[i]) / 8;
  }
  const auto first = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {p, q1, q2, q3});
  Tet::Cell lone{first, first + 1, first + 2, first + 3};
  if (orient(p, q1, q2, q3) < 0) std::swap(lone[2], lone[3]);
  m.cells.push_back(lone);
  m.cell_region.push_back(0);
  expect_found(m, "nested component", "inside face");
}

TEST_P(ConformityOracle, a_grid_with_a_cavity_conforms_and_a_hanging_vertex_in_it_is_found) {
  // The middle cube of a 3^3 grid removed: two components, the cavity's inside the body's box.
  Tet m = perturbed_grid(3, rng);
  remove_cubes(m, 3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; });
  expect_agree(m, "cavity");
  EXPECT_TRUE(oracle(m) == std::nullopt);
  const auto [key, users] = random_interior_face(m, rng);
  hang_in_face(m, users[0].first, users[0].second);
  expect_agree(m, "cavity, hanging in a face");
  EXPECT_TRUE(oracle(m).has_value());
}

TEST_P(ConformityOracle, a_body_in_a_cavity_and_a_body_in_a_notch_conform) {
  // A 5^3 grid without its middle 3^3 cubes, a half-size cube floating in the cavity: three
  // components, nested body / cavity / body.
  Tet m = perturbed_grid(5, rng);
  remove_cubes(m, 5, [](int i, int j, int k) {
    return i >= 1 && i <= 3 && j >= 1 && j <= 3 && k >= 1 && k <= 3;
  });
  append(m, perturbed_grid(1, rng), 0.5, {2.25, 2.25, 2.25});
  expect_agree(m, "body in a cavity");
  EXPECT_TRUE(oracle(m) == std::nullopt);
  // An L of three columns and a small cube in its notch: the cube's box lies in the L's, but
  // the cube is outside the L.
  Tet l = perturbed_grid(2, rng);
  remove_cubes(l, 2, [](int i, int j, int) { return i == 1 && j == 1; });
  append(l, perturbed_grid(1, rng), 0.5, {1.25, 1.25, 0.5});
  expect_agree(l, "body in a notch");
  EXPECT_TRUE(oracle(l) == std::nullopt);
}

TEST(ConformityOracleFixed, a_vertex_hanging_where_the_boundary_folds_onto_itself) {
  // Four tetrahedra fan once around the edge (0, 1) on the z axis; the last corner, 6, comes
  // back to the plane of the first face (0, 1, 2), inside it. The boundary is one closed,
  // consistently oriented surface, so only its self-contact shows the hanging vertex.
  Tet m;
  m.vertices = {{0, 0, 0},    {0, 0, 1},    {1, 0, 0.5},  {0, 1, 0.5},
                {-1, 0, 0.5}, {0, -1, 0.5}, {0.5, 0, 0.5}};
  for (std::uint32_t i = 2; i < 6; ++i) {
    Tet::Cell t{0, 1, i, i + 1};
    if (orient(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]) < 0)
      std::swap(t[2], t[3]);
    m.cells.push_back(t);
    m.cell_region.push_back(0);
  }
  expect_found(m, "fold", "inside face (0, 1, 2)");
}

INSTANTIATE_TEST_SUITE_P(Seeds, ConformityOracle, ::testing::Range(1, 9));

}  // namespace
}  // namespace treemesh::mesh
