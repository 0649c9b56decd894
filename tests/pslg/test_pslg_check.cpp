// Tests of treemesh::mesh::check_pslg and the in-code builders of pslg_build.h: every defect with
// its message checked, exactness on near-degenerate input, agreement with a brute-force
// all-pairs oracle in exact integer arithmetic, inputs of 100k segments, and the shared corpus
// of Triangle .poly files when it is present.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/paths.h"
#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/geometry/pslg.h"
#include "treemesh/io/poly_reader.h"
#include "treemesh/pslg/pslg_build.h"
#include "treemesh/pslg/pslg_check.h"

namespace {

namespace fs = std::filesystem;
using treemesh::InputError;
using treemesh::Vec;
using treemesh::mesh::check_pslg;
using treemesh::mesh::Pslg;
using treemesh::mesh::pslg_from_points;
using treemesh::mesh::pslg_from_polygons;
using Seg = std::array<std::uint32_t, 2>;

/// A code-built PSLG (no source, lines 0): messages number from 1.
Pslg make(const std::vector<Vec<2>>& v, const std::vector<Seg>& s = {}) {
  Pslg p = pslg_from_points(v);
  p.segments = s;
  p.segment_markers.assign(s.size(), 0);
  p.segment_line.assign(s.size(), 0);
  return p;
}

/// As if read from `file`: vertex i on line 1 + i + 1, segment i right after the vertices.
Pslg from_file(const std::vector<Vec<2>>& v, const std::vector<Seg>& s, int first_index = 1,
               const std::string& file = "f.poly") {
  Pslg p = make(v, s);
  p.source = file;
  p.first_index = first_index;
  for (std::size_t i = 0; i < v.size(); ++i) p.vertex_line[i] = 2 + i;
  for (std::size_t i = 0; i < s.size(); ++i) p.segment_line[i] = 3 + v.size() + i;
  return p;
}

/// The message of the InputError check_pslg throws, or "" (with a failure) when it does not.
std::string defect(const Pslg& p) {
  try {
    check_pslg(p);
    ADD_FAILURE() << "check_pslg accepted the PSLG";
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
  return "";
}

void expect_defect(const Pslg& p, std::initializer_list<std::string> words) {
  const std::string msg = defect(p);
  for (const auto& w : words)
    EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
}

const Vec<2> kSquare[4] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};

// ---------------------------------------------------------------------------------------------
// Builders

TEST(PslgBuild, polygons_are_joined_ring_by_ring_and_marked_with_the_ring_number) {
  const Pslg p = pslg_from_polygons({{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{1, 1}, {1, 2}, {2, 1}}},
                                    {{1.2, 1.2}});
  ASSERT_EQ(p.vertices.size(), 7u);
  EXPECT_EQ(p.vertices[4], (Vec<2>{1, 1}));
  EXPECT_EQ(p.segments, (std::vector<Seg>{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                          {6, 4}}));
  EXPECT_EQ(p.segment_markers, (std::vector<int>{1, 1, 1, 1, 2, 2, 2}));
  EXPECT_EQ(p.holes, (std::vector<Vec<2>>{{1.2, 1.2}}));
  EXPECT_EQ(p.vertex_markers.size(), 7u);
  EXPECT_EQ(p.vertex_attributes.size(), 7u);
  EXPECT_EQ(p.vertex_line, std::vector<std::size_t>(7, 0));
  EXPECT_EQ(p.segment_line, std::vector<std::size_t>(7, 0));
  EXPECT_EQ(p.hole_line, std::vector<std::size_t>(1, 0));
  EXPECT_TRUE(p.source.empty());
  EXPECT_NO_THROW(check_pslg(p));
}

TEST(PslgBuild, a_ring_repeating_its_first_point_at_the_end_is_closed_once) {
  const Pslg p = pslg_from_polygons({{{0, 0}, {1, 0}, {0, 1}, {0, 0}}});
  EXPECT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.segments, (std::vector<Seg>{{0, 1}, {1, 2}, {2, 0}}));
  EXPECT_NO_THROW(check_pslg(p));
}

TEST(PslgBuild, a_ring_of_fewer_than_three_points_is_rejected) {
  try {
    pslg_from_polygons({{{0, 0}, {1, 0}, {0, 1}}, {{5, 5}, {6, 6}, {5, 5}}});
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ring 2 has 2 points; a closed polygon needs at least 3");
  }
}

TEST(PslgBuild, points_give_vertices_only) {
  const Pslg p = pslg_from_points({{0, 0}, {1, 0}, {3, 2}});
  EXPECT_EQ(p.vertices.size(), 3u);
  EXPECT_TRUE(p.segments.empty());
  EXPECT_EQ(p.vertex_markers, (std::vector<int>{0, 0, 0}));
  EXPECT_NO_THROW(check_pslg(p));
}

// ---------------------------------------------------------------------------------------------
// Valid input

TEST(PslgCheck, a_square_with_a_hole_a_region_and_free_vertices_is_valid) {
  Pslg p = pslg_from_polygons({{kSquare[0], kSquare[1], kSquare[2], kSquare[3]},
                               {{1, 1}, {2, 1}, {2, 2}, {1, 2}}},
                              {{1.5, 1.5}});
  p.regions.push_back({{3, 3}, 2, 0.5});
  p.region_line.push_back(0);
  for (const Vec<2> x : {Vec<2>{3, 1}, Vec<2>{0.5, 3.5}}) {
    p.vertices.push_back(x);
    p.vertex_markers.push_back(0);
    p.vertex_attributes.emplace_back();
    p.vertex_line.push_back(0);
  }
  EXPECT_NO_THROW(check_pslg(p));
}

TEST(PslgCheck, segments_sharing_an_endpoint_are_fine_even_when_collinear_and_opposite) {
  // A star around vertex 2 whose spokes to vertices 1 and 3 are collinear, opposite directions.
  EXPECT_NO_THROW(check_pslg(make({{0, 0}, {1, 1}, {2, 2}, {3, 0}, {0, 3}, {-1, 2}},
                                  {{1, 0}, {1, 2}, {1, 3}, {1, 4}, {1, 5}, {0, 3}})));
}

TEST(PslgCheck, collinear_segments_that_do_not_meet_are_fine) {
  EXPECT_NO_THROW(check_pslg(make({{0, 0}, {1, 0}, {2, 0}, {3, 0}}, {{0, 1}, {2, 3}})));
}

TEST(PslgCheck, dangling_segments_and_open_chains_are_legal) {
  EXPECT_NO_THROW(check_pslg(make({{0, 0}, {4, 0}, {4, 4}, {2, 2}}, {{0, 1}, {1, 2}, {2, 3}})));
}

// ---------------------------------------------------------------------------------------------
// Each defect, with its message

TEST(PslgCheck, no_vertices) {
  EXPECT_EQ(defect(Pslg{}), "the PSLG has no vertices");
  Pslg p;
  p.source = "empty.poly";
  EXPECT_EQ(defect(p), "empty.poly: the PSLG has no vertices");
}

TEST(PslgCheck, a_non_finite_vertex_coordinate) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(defect(make({{0, 0}, {nan, 1}})), "vertex 2 has a non-finite coordinate (nan, 1)");
  EXPECT_EQ(defect(from_file({{0, 0}, {1, 1}, {2, -inf}}, {})),
            "f.poly:4: vertex 3 has a non-finite coordinate (2, -inf)");
}

TEST(PslgCheck, a_segment_referencing_a_missing_vertex) {
  EXPECT_EQ(defect(from_file({{0, 0}, {1, 0}, {0, 1}}, {{0, 1}, {1, 4}})),
            "f.poly:7: segment 2 references vertex 5, which does not exist (vertices are "
            "numbered 1..3)");
}

TEST(PslgCheck, a_zero_length_segment_joining_a_vertex_to_itself) {
  EXPECT_EQ(defect(from_file({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}})),
            "f.poly:6: segment 2 has zero length: both endpoints are vertex 2");
}

TEST(PslgCheck, a_zero_length_segment_between_two_vertices_at_the_same_point) {
  // Reported as a zero-length segment, not as the duplicate vertices it also implies.
  EXPECT_EQ(defect(from_file({{0, 0}, {1, 0}, {1, 0}}, {{0, 1}, {1, 2}})),
            "f.poly:7: segment 2 has zero length: its endpoints vertex 2 (line 3) and vertex 3 "
            "(line 4) are both at (1, 0)");
}

TEST(PslgCheck, duplicate_vertices_name_both_with_their_lines) {
  std::vector<Vec<2>> v(9);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {static_cast<double>(i), 7};
  v[2] = {0.5, 0.25};
  v[8] = {0.5, 0.25};
  Pslg p = from_file(v, {});
  p.vertex_line[2] = 6;
  p.vertex_line[8] = 12;
  EXPECT_EQ(defect(p), "f.poly:6: vertex 3 is duplicated by vertex 9 (line 12): both are at "
                       "(0.5, 0.25)");
}

TEST(PslgCheck, duplicate_segments_in_either_direction) {
  EXPECT_EQ(defect(from_file({{0, 0}, {1, 0}, {0, 1}}, {{0, 1}, {1, 2}, {2, 0}, {1, 0}})),
            "f.poly:6: segment 1 is duplicated by segment 4 (line 9): both join vertex 1 and "
            "vertex 2");
}

TEST(PslgCheck, two_crossing_segments_give_file_line_both_numbers_and_the_point) {
  // Ten segments; segments 4 and 9 cross at (0.5, 0.25).
  std::vector<Vec<2>> v;
  std::vector<Seg> s;
  for (int i = 0; i < 10; ++i) {
    v.push_back({10.0 + i, 0});
    v.push_back({10.0 + i, 1});
    s.push_back({static_cast<std::uint32_t>(2 * i), static_cast<std::uint32_t>(2 * i + 1)});
  }
  v[6] = {0, 0};
  v[7] = {1, 0.5};
  v[16] = {0, 0.5};
  v[17] = {1, 0};
  Pslg p = from_file(v, s);
  p.segment_line[3] = 17;
  p.segment_line[8] = 22;
  EXPECT_EQ(defect(p), "f.poly:17: segment 4 crosses segment 9 (line 22) at (0.5, 0.25)");
}

TEST(PslgCheck, a_collinear_overlap_is_reported_with_the_shared_piece) {
  EXPECT_EQ(defect(make({{0, 0}, {2, 0}, {1, 0}, {3, 0}}, {{0, 1}, {2, 3}})),
            "segment 1 overlaps segment 2 from (1, 0) to (2, 0)");
  // One segment inside the other.
  EXPECT_EQ(defect(make({{0, 0}, {3, 3}, {1, 1}, {2, 2}}, {{0, 1}, {2, 3}})),
            "segment 1 overlaps segment 2 from (1, 1) to (2, 2)");
}

TEST(PslgCheck, a_collinear_overlap_from_a_shared_endpoint_is_an_error) {
  EXPECT_EQ(defect(make({{0, 0}, {2, 0}, {1, 0}}, {{0, 1}, {0, 2}})),
            "segment 1 overlaps segment 2 from (0, 0) to (1, 0)");
  EXPECT_EQ(defect(make({{0, 0}, {2, 0}, {3, 0}}, {{1, 0}, {1, 2}, {2, 0}})),
            "segment 1 overlaps segment 3 from (0, 0) to (2, 0)");
}

TEST(PslgCheck, a_t_junction_is_a_vertex_lying_on_a_segment) {
  Pslg p = from_file({{0, 0}, {4, 0}, {2, 3}, {9, 9}, {8, 9}, {8, 8}, {2, 0}},
                     {{3, 4}, {4, 5}, {0, 1}, {2, 6}});
  p.vertex_line[6] = 8;
  p.segment_line[2] = 15;
  EXPECT_EQ(defect(p), "f.poly:8: vertex 7 lies on segment 3 (line 15) at (2, 0) without being "
                       "one of its endpoints");
}

TEST(PslgCheck, a_free_vertex_on_a_segment_is_an_error) {
  EXPECT_EQ(defect(make({{0, 0}, {4, 4}, {1, 1}}, {{0, 1}})),
            "vertex 3 lies on segment 1 at (1, 1) without being one of its endpoints");
}

TEST(PslgCheck, touching_and_near_misses_are_decided_exactly) {
  // 3 * fl(1/3) rounds to 1, so a floating-point orientation of (0,0), (3,1), (1, fl(1/3)) is 0;
  // exactly, the vertex lies below the segment by about 1.9e-17: no contact.
  const Vec<2> near{1, 1.0 / 3};
  EXPECT_NO_THROW(check_pslg(make({{0, 0}, {3, 1}, near, {1, -5}}, {{0, 1}, {2, 3}})));
  // (1.5, 0.5) is exactly on it.
  expect_defect(make({{0, 0}, {3, 1}, {1.5, 0.5}, {1, -5}}, {{0, 1}, {2, 3}}),
                {"vertex 3 lies on segment 1"});
  // A crossing by 1e-17 past the segment is a crossing.
  const double below = std::nextafter(1.0 / 3, 0.0);
  expect_defect(make({{0, 0}, {3, 1}, {1, 0.5}, {1, below}}, {{0, 1}, {2, 3}}),
                {"segment 1 crosses segment 2 at ("});
}

TEST(PslgCheck, numbering_follows_a_file_numbered_from_zero) {
  EXPECT_EQ(defect(from_file({{0, 0}, {4, 4}, {1, 1}}, {{0, 1}}, 0, "z.poly")),
            "z.poly:4: vertex 2 lies on segment 0 (line 6) at (1, 1) without being one of its "
            "endpoints");
}

TEST(PslgCheck, the_defect_appearing_earliest_in_the_file_is_reported) {
  // Segments 1 x 4 and 2 x 3 both cross: 2 x 3 is complete first (at segment 3).
  const std::vector<Vec<2>> v = {{0, 0}, {2, 2}, {10, 0}, {12, 2}, {10, 2}, {12, 0},
                                 {0, 2}, {2, 0}};
  EXPECT_EQ(defect(make(v, {{0, 1}, {2, 3}, {4, 5}, {6, 7}})),
            "segment 2 crosses segment 3 at (11, 1)");
}

TEST(PslgCheck, hole_and_region_seeds_outside_the_vertices_box) {
  Pslg p = pslg_from_polygons({{kSquare[0], kSquare[1], kSquare[2], kSquare[3]}}, {{5, 1}});
  EXPECT_EQ(defect(p), "hole 1 at (5, 1) lies outside the bounding box of the vertices, (0, 0) "
                       "to (4, 4)");
  p.holes = {{1, 1}};
  p.source = "r.poly";
  p.first_index = 1;
  p.regions = {{{2, 2}, 1, -1}, {{-0.5, 2}, 2, -1}};
  p.region_line = {30, 31};
  EXPECT_EQ(defect(p), "r.poly:31: region 2 at (-0.5, 2) lies outside the bounding box of the "
                       "vertices, (0, 0) to (4, 4)");
}

TEST(PslgCheck, hole_and_region_seeds_on_a_segment_or_its_endpoint) {
  Pslg p = pslg_from_polygons({{kSquare[0], kSquare[1], kSquare[2], kSquare[3]}},
                              {{1, 1}, {2, 4}});
  p.hole_line = {40, 41};
  EXPECT_EQ(defect(p), "line 41: hole 2 at (2, 4) lies on segment 3");
  p.hole_line = {0, 0};
  p.holes = {{4, 4}};  // a vertex: on the closed segments 2 and 3
  EXPECT_EQ(defect(p), "hole 1 at (4, 4) lies on segment 2");
  p.holes.clear();
  p.hole_line.clear();
  p.regions = {{{0, 1}, 0, -1}};
  p.region_line = {0};
  EXPECT_EQ(defect(p), "region 1 at (0, 1) lies on segment 4");
}

TEST(PslgCheck, non_finite_seeds_and_region_values) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Pslg p = pslg_from_polygons({{kSquare[0], kSquare[1], kSquare[2], kSquare[3]}}, {{nan, 1}});
  EXPECT_EQ(defect(p), "hole 1 has a non-finite coordinate (nan, 1)");
  p.holes.clear();
  p.regions = {{{1, 1}, nan, -1}};
  EXPECT_EQ(defect(p), "region 1 has a non-finite attribute nan");
  p.regions = {{{1, 1}, 0, nan}};
  EXPECT_EQ(defect(p), "region 1 has a NaN maximum area");
}

// ---------------------------------------------------------------------------------------------
// From a file, end to end

class PslgCheckFile : public treemesh::testing::TempDirTest {};

TEST_F(PslgCheckFile, a_crossing_in_a_poly_file_is_reported_with_its_lines) {
  const auto path = write("bowtie.poly",
                          "# a bow tie: segments 2 and 4 cross\n"
                          "4 2 0 0\n"
                          "0 0 0\n"
                          "1 2 0\n"
                          "2 0 1\n"
                          "3 2 1\n"
                          "4 0\n"
                          "0 0 1\n"
                          "1 1 2\n"
                          "2 2 3\n"
                          "3 3 0\n"
                          "0\n");
  EXPECT_EQ(defect(treemesh::io::read_poly(path)),
            path + ":9: segment 1 crosses segment 3 (line 11) at (1, 0.5)");
}

TEST_F(PslgCheckFile, vertices_from_a_node_file_are_named_without_a_line) {
  write("dup.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 0\n");
  const auto path = write("dup.poly", "0 2 0 0\n0 0\n0\n");
  EXPECT_EQ(defect(treemesh::io::read_poly(path)),
            path + ": vertex 1 is duplicated by vertex 3: both are at (0, 0)");
}

// ---------------------------------------------------------------------------------------------
// Against a brute-force oracle in exact integer arithmetic

using I = long long;
using IPoint = std::array<I, 2>;

int sign(I v) { return (v > 0) - (v < 0); }
int orient(const IPoint& a, const IPoint& b, const IPoint& c) {
  return sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}
I dot(const IPoint& a, const IPoint& b, const IPoint& c) {  // (b - a) . (c - a)
  return (b[0] - a[0]) * (c[0] - a[0]) + (b[1] - a[1]) * (c[1] - a[1]);
}

/// The message check_pslg must give for segments and vertices in general position apart from
/// contacts (distinct vertices, no zero-length or duplicate segments), found by testing all
/// pairs; "" when valid.
std::string oracle(const std::vector<IPoint>& v, const std::vector<Seg>& s) {
  using Key = std::pair<std::uint32_t, std::uint32_t>;
  std::optional<Key> overlap, cross, on;
  for (std::uint32_t i = 0; i < s.size(); ++i) {
    const IPoint &a = v[s[i][0]], &b = v[s[i][1]];
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      const IPoint &c = v[s[j][0]], &d = v[s[j][1]];
      const int o1 = orient(a, b, c), o2 = orient(a, b, d);
      if (o1 == 0 && o2 == 0) {  // collinear: positive-length intersection of the projections
        const I len = dot(a, b, b), tc = dot(a, b, c), td = dot(a, b, d);
        if (std::max<I>(0, std::min(tc, td)) < std::min(len, std::max(tc, td)))
          overlap = std::min(overlap.value_or(Key{j, i}), Key{j, i});
        continue;
      }
      const int o3 = orient(c, d, a), o4 = orient(c, d, b);
      if (o1 * o2 < 0 && o3 * o4 < 0) cross = std::min(cross.value_or(Key{j, i}), Key{j, i});
    }
    for (std::uint32_t k = 0; k < v.size(); ++k) {
      if (k == s[i][0] || k == s[i][1]) continue;
      if (orient(a, b, v[k]) == 0 && dot(a, b, v[k]) > 0 && dot(b, a, v[k]) > 0)
        on = std::min(on.value_or(Key{i, k}), Key{i, k});
    }
  }
  const auto n = [](std::uint32_t i) { return std::to_string(i + 1); };
  if (overlap) return "segment " + n(overlap->second) + " overlaps segment " + n(overlap->first);
  if (cross) return "segment " + n(cross->second) + " crosses segment " + n(cross->first);
  if (on) return "vertex " + n(on->second) + " lies on segment " + n(on->first);
  return "";
}

/// Random PSLGs on a small integer lattice (so that contacts of every kind are frequent), mapped
/// exactly to doubles far from the origin; check_pslg must report what the oracle finds.
void compare_with_oracle(int lattice, int max_vertices, int max_segments, int trials,
                         unsigned seed) {
  std::mt19937 rng(seed);
  int invalid = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::set<IPoint> used;
    std::vector<IPoint> iv;
    const int nv = std::uniform_int_distribution<int>(2, max_vertices)(rng);
    std::uniform_int_distribution<I> coord(0, lattice);
    while (static_cast<int>(iv.size()) < nv) {
      const IPoint x{coord(rng), coord(rng)};
      if (used.insert(x).second) iv.push_back(x);
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    std::vector<Seg> s;
    const int ns = std::uniform_int_distribution<int>(0, max_segments)(rng);
    std::uniform_int_distribution<std::uint32_t> pick(0, nv - 1);
    for (int k = 0; k < 4 * ns && static_cast<int>(s.size()) < ns; ++k) {
      const std::uint32_t a = pick(rng), b = pick(rng);
      if (a == b || !seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
      s.push_back({a, b});
    }
    std::vector<Vec<2>> v;
    for (const auto& x : iv)
      v.push_back({1000 + 0.125 * static_cast<double>(x[0]), -50 + 0.125 * static_cast<double>(x[1])});
    const std::string expected = oracle(iv, s);
    const Pslg p = make(v, s);
    SCOPED_TRACE("trial " + std::to_string(trial));
    if (expected.empty()) {
      EXPECT_NO_THROW(check_pslg(p));
      continue;
    }
    ++invalid;
    const std::string msg = defect(p);
    EXPECT_EQ(msg.rfind(expected, 0), 0u) << "expected '" << expected << "...', got: " << msg;
  }
  // The lattice makes both outcomes common; a generator producing only one would test little.
  EXPECT_GT(invalid, trials / 10);
  EXPECT_LT(invalid, trials - trials / 10);
}

TEST(PslgCheckOracle, small_lattice_with_many_degenerate_contacts) {
  compare_with_oracle(/*lattice=*/6, /*max_vertices=*/12, /*max_segments=*/6, /*trials=*/3000, 1);
}

TEST(PslgCheckOracle, larger_inputs_spread_over_many_grid_cells) {
  compare_with_oracle(/*lattice=*/400, /*max_vertices=*/300, /*max_segments=*/25, /*trials=*/300,
                      2);
}

// ---------------------------------------------------------------------------------------------
// 100k segments (an all-pairs test would take minutes; the grid takes well under a second)

TEST(PslgCheckScale, a_polygon_of_100k_edges_is_valid) {
  const int n = 100000;
  std::vector<Vec<2>> ring;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    ring.push_back({std::cos(t) * (1 + 0.1 * std::sin(50 * t)), std::sin(t)});
  }
  EXPECT_NO_THROW(check_pslg(pslg_from_polygons({ring}, {{0, 0}})));
}

TEST(PslgCheckScale, one_crossing_among_100k_segments_and_long_spokes_is_found) {
  // A 316 x 316 array of short horizontal segments, 200 long spokes fanning out from a hub to
  // the left of it (each through hundreds of grid cells), and then one extra segment crossing a
  // short one near the end.
  std::vector<Vec<2>> v;
  std::vector<Seg> s;
  const int m = 316;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const auto a = static_cast<std::uint32_t>(v.size());
      v.push_back({1.0 * i, 1.0 * j});
      v.push_back({i + 0.5, 1.0 * j});
      s.push_back({a, a + 1});
    }
  const auto hub = static_cast<std::uint32_t>(v.size());
  v.push_back({-100, -100});
  for (int k = 0; k < 200; ++k) {
    v.push_back({-1, -100.5 + 2.5 * k});
    s.push_back({hub, static_cast<std::uint32_t>(v.size() - 1)});
  }
  EXPECT_NO_THROW(check_pslg(make(v, s)));
  const auto a = static_cast<std::uint32_t>(v.size());
  v.push_back({300.25, 299.5});
  v.push_back({300.25, 300.5});
  s.push_back({a, a + 1});
  const std::size_t ns = s.size();
  EXPECT_EQ(defect(make(v, s)), "segment " + std::to_string(300 * m + 300 + 1) +
                                    " crosses segment " + std::to_string(ns) + " at (300.25, 300)");
}

// ---------------------------------------------------------------------------------------------
// The shared corpus of Triangle .poly files

TEST(PslgCheckCorpus, every_poly2d_file_reads_and_the_documented_ones_are_valid) {
  const fs::path dir = fs::path(treemesh::testing::shared_dir()) / "corpus" / "poly2d";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no corpus at " << dir;
  // From corpus/README.md: nodes, segments, holes, regions; none has duplicate nodes, crossings
  // or touching segments, so all must pass check_pslg.
  struct Counts {
    std::size_t v, s, h, r;
  };
  const std::map<std::string, Counts> documented = {
      {"A.poly", {29, 29, 1, 0}},          {"face.poly", {26, 22, 3, 0}},
      {"box.poly", {8, 5, 1, 0}},          {"double_hex.poly", {96, 96, 2, 0}},
      {"double_hex3.poly", {16, 16, 2, 0}}, {"la.poly", {141, 148, 0, 6}},
      {"square_circle_hole.poly", {826, 135, 1, 0}}};
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".poly") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    Pslg p;
    ASSERT_NO_THROW(p = treemesh::io::read_poly(entry.path().string()));
    std::string outcome = "valid";
    try {
      check_pslg(p);
    } catch (const InputError& e) {
      outcome = e.what();
    }
    ::testing::Test::RecordProperty(name, outcome);
    const auto it = documented.find(name);
    if (it == documented.end()) continue;  // undocumented: may legitimately be defective
    EXPECT_EQ(p.vertices.size(), it->second.v);
    EXPECT_EQ(p.segments.size(), it->second.s);
    EXPECT_EQ(p.holes.size(), it->second.h);
    EXPECT_EQ(p.regions.size(), it->second.r);
    EXPECT_EQ(outcome, "valid");
  }
  EXPECT_GE(files, static_cast<int>(documented.size()));
}

}  // namespace
