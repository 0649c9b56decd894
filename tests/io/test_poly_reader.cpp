// Tests of treemesh::io::read_poly: every feature of Triangle's .poly format (attributes,
// markers, holes, regions with and without area, numbering from 0 and 1, comments, the .node
// companion) and every error path, with the message checked (file, line and the defect).

#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/io/poly_reader.h"
#include "treemesh/geometry/pslg.h"

namespace {

using treemesh::InputError;
using treemesh::IoError;
using treemesh::ParseError;
using treemesh::io::read_poly;
using treemesh::mesh::Pslg;
using Lines = std::vector<std::size_t>;

class PolyReader : public treemesh::testing::TempDirTest {
 protected:
  /// Expects read_poly(path) to throw a ParseError for `file` (default: path) at `line` whose
  /// message starts "FILE:LINE: " and contains every word; returns the message.
  static std::string expect_parse_error(const std::string& path, std::size_t line,
                                        std::initializer_list<std::string> words,
                                        std::string file = "") {
    if (file.empty()) file = path;
    try {
      read_poly(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), file) << msg;
      EXPECT_EQ(e.line(), line) << msg;
      EXPECT_EQ(msg.rfind(file + ":" + std::to_string(line) + ": ", 0), 0u) << msg;
      for (const auto& w : words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
      return msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected ParseError, got: " << e.what();
    }
    return "";
  }

  /// Expects an exception of exactly kind E (not a ParseError) containing every word.
  template <class E>
  static void expect_error(const std::string& path, std::initializer_list<std::string> words) {
    try {
      read_poly(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const ParseError& e) {
      ADD_FAILURE() << "unexpected ParseError: " << e.what();
    } catch (const E& e) {
      const std::string msg = e.what();
      for (const auto& w : words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
  }
};

/// A unit square (vertices 1..4, one marker column) with one segment section and no holes;
/// `tail` follows the segments (the holes section and what comes after).
std::string square(const std::string& tail = "0\n") {
  return "4 2 0 1\n"
         "1 0 0 5\n"
         "2 1 0 5\n"
         "3 1 1 5\n"
         "4 0 1 5\n"
         "4 1\n"
         "1 1 2 7\n"
         "2 2 3 7\n"
         "3 3 4 7\n"
         "4 4 1 7\n" +
         tail;
}

// ---------------------------------------------------------------------------------------------
// The format

TEST_F(PolyReader, reads_every_section_with_attributes_markers_holes_and_regions) {
  const auto path = write("full.poly",
                          "# A square with a square hole and two regions.\n"
                          "8 2 2 1\n"
                          "1  0 0   0.5 -1   1\n"
                          "2  4 0   1.5 -2   1\n"
                          "3  4 4   2.5 -3   2\n"
                          "4  0 4   3.5 -4   2\n"
                          "5  1 1   0   0    0\n"
                          "6  3 1   0   0    0\n"
                          "7  3 3   0   0    0\n"
                          "8  1 3   0   0    -3\n"
                          "8 1\n"
                          "1 1 2 10\n"
                          "2 2 3 10\n"
                          "3 3 4 11\n"
                          "4 4 1 11\n"
                          "5 5 6 0\n"
                          "6 6 7 0\n"
                          "7 7 8 0\n"
                          "8 8 5 -4\n"
                          "1\n"
                          "1 2 2\n"
                          "2\n"
                          "1 0.5 0.5 7 0.25\n"
                          "2 3.5 3.5 -2 0.125\n");
  const Pslg p = read_poly(path);
  EXPECT_EQ(p.source, path);
  EXPECT_EQ(p.first_index, 1);
  ASSERT_EQ(p.vertices.size(), 8u);
  EXPECT_EQ(p.vertices[1], (treemesh::Vec<2>{4, 0}));
  EXPECT_EQ(p.vertices[7], (treemesh::Vec<2>{1, 3}));
  ASSERT_EQ(p.vertex_attributes.size(), 8u);
  EXPECT_EQ(p.vertex_attributes[2], (std::vector<double>{2.5, -3}));
  EXPECT_EQ(p.vertex_attributes[4], (std::vector<double>{0, 0}));
  EXPECT_EQ(p.vertex_markers, (std::vector<int>{1, 1, 2, 2, 0, 0, 0, -3}));
  EXPECT_EQ(p.vertex_line, (Lines{3, 4, 5, 6, 7, 8, 9, 10}));
  ASSERT_EQ(p.segments.size(), 8u);
  EXPECT_EQ(p.segments[0], (std::array<std::uint32_t, 2>{0, 1}));  // 0-based whatever the file
  EXPECT_EQ(p.segments[7], (std::array<std::uint32_t, 2>{7, 4}));
  EXPECT_EQ(p.segment_markers, (std::vector<int>{10, 10, 11, 11, 0, 0, 0, -4}));
  EXPECT_EQ(p.segment_line, (Lines{12, 13, 14, 15, 16, 17, 18, 19}));
  ASSERT_EQ(p.holes.size(), 1u);
  EXPECT_EQ(p.holes[0], (treemesh::Vec<2>{2, 2}));
  EXPECT_EQ(p.hole_line, (Lines{21}));
  ASSERT_EQ(p.regions.size(), 2u);
  EXPECT_EQ(p.regions[0].point, (treemesh::Vec<2>{0.5, 0.5}));
  EXPECT_EQ(p.regions[0].attribute, 7);
  EXPECT_EQ(p.regions[0].max_area, 0.25);
  EXPECT_EQ(p.regions[1].attribute, -2);
  EXPECT_EQ(p.regions[1].max_area, 0.125);
  EXPECT_EQ(p.region_line, (Lines{23, 24}));
}

TEST_F(PolyReader, numbering_from_zero_is_kept_for_messages_and_removed_from_indices) {
  const auto path = write("zero.poly",
                          "3 2 0 0\n"
                          "0 0 0\n"
                          "1 1 0\n"
                          "2 0 1\n"
                          "3 0\n"
                          "0 0 1\n"
                          "1 1 2\n"
                          "2 2 0\n"
                          "0\n");
  const Pslg p = read_poly(path);
  EXPECT_EQ(p.first_index, 0);
  ASSERT_EQ(p.segments.size(), 3u);
  EXPECT_EQ(p.segments[2], (std::array<std::uint32_t, 2>{2, 0}));
  EXPECT_EQ(p.vertex_markers, (std::vector<int>{0, 0, 0}));    // no marker column: 0
  EXPECT_EQ(p.segment_markers, (std::vector<int>{0, 0, 0}));
  ASSERT_EQ(p.vertex_attributes.size(), 3u);                   // one (empty) list per vertex
  EXPECT_TRUE(p.vertex_attributes[0].empty());
  EXPECT_TRUE(p.holes.empty());
  EXPECT_TRUE(p.regions.empty());
}

TEST_F(PolyReader, comments_blank_lines_crlf_and_number_spellings_are_accepted) {
  const auto path = write("comments.poly",
                          "# leading comment\r\n"
                          "\r\n"
                          "  3 2 0 1   # header comment\r\n"
                          "1 +0.0 -.5e1 2#marker glued to a comment\r\n"
                          "   # indented comment line\r\n"
                          "2\t1E-3\t0 0\r\n"
                          "3 -0 4 0\r\n"
                          "\t\r\n"
                          "2 0 # segments\r\n"
                          "1 1 2\r\n"
                          "2 2 3 # trailing\r\n"
                          "1\r\n"
                          "1 0.001 -1\r\n"
                          "# the end");
  const Pslg p = read_poly(path);
  ASSERT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.vertices[0], (treemesh::Vec<2>{0, -5}));
  EXPECT_EQ(p.vertices[1], (treemesh::Vec<2>{1e-3, 0}));
  EXPECT_EQ(p.vertex_markers, (std::vector<int>{2, 0, 0}));
  EXPECT_EQ(p.vertex_line, (Lines{4, 6, 7}));
  EXPECT_EQ(p.segment_line, (Lines{10, 11}));
  EXPECT_EQ(p.hole_line, (Lines{13}));
}

TEST_F(PolyReader, region_values_follow_triangle_and_non_positive_area_is_none) {
  const auto path = write("regions.poly", square("0\n"
                                                 "5\n"
                                                 "1 0.5 0.5 3 0.01\n"
                                                 "2 0.5 0.5 4\n"
                                                 "3 0.5 0.5\n"
                                                 "4 0.5 0.5 5 -1\n"
                                                 "5 0.5 0.5 6 0\n"));
  const Pslg p = read_poly(path);
  ASSERT_EQ(p.regions.size(), 5u);
  EXPECT_EQ(p.regions[0].attribute, 3);
  EXPECT_EQ(p.regions[0].max_area, 0.01);
  EXPECT_EQ(p.regions[1].attribute, 4);
  EXPECT_EQ(p.regions[1].max_area, 4);  // one value: attribute and area, as in Triangle
  EXPECT_EQ(p.regions[2].attribute, 0);
  EXPECT_LT(p.regions[2].max_area, 0);
  EXPECT_EQ(p.regions[3].attribute, 5);
  EXPECT_LT(p.regions[3].max_area, 0);
  EXPECT_EQ(p.regions[4].attribute, 6);
  EXPECT_LT(p.regions[4].max_area, 0);  // Triangle ignores a zero area too
  EXPECT_EQ(p.region_line, (Lines{13, 14, 15, 16, 17}));
}

TEST_F(PolyReader, the_regions_section_is_optional_and_may_be_empty) {
  EXPECT_TRUE(read_poly(write("none.poly", square("0\n"))).regions.empty());
  EXPECT_TRUE(read_poly(write("zero.poly", square("0\n0\n"))).regions.empty());
}

TEST_F(PolyReader, omitted_header_fields_default_as_in_triangle) {
  const auto path = write("short.poly",
                          "3\n"  // dimension 2, no attributes, no markers
                          "1 0 0\n"
                          "2 1 0\n"
                          "3 0 1\n"
                          "1\n"  // no segment markers
                          "1 1 2\n"
                          "0\n");
  const Pslg p = read_poly(path);
  EXPECT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.segments.size(), 1u);
  EXPECT_EQ(p.segment_markers, (std::vector<int>{0}));
}

TEST_F(PolyReader, vertices_come_from_the_node_file_when_the_poly_lists_none) {
  write("shape.node",
        "# the vertices of shape.poly\n"
        "3 2 1 1\n"
        "0 0 0 9.5 1\n"
        "1 2 0 8.5 1\n"
        "2 0 2 7.5 0\n");
  const auto path = write("shape.poly",
                          "0 2 0 0\n"
                          "3 1\n"
                          "0 0 1 4\n"
                          "1 1 2 4\n"
                          "2 2 0 4\n"
                          "0\n");
  const Pslg p = read_poly(path);
  EXPECT_EQ(p.source, path);
  EXPECT_EQ(p.first_index, 0);
  ASSERT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.vertices[1], (treemesh::Vec<2>{2, 0}));
  EXPECT_EQ(p.vertex_attributes[2], (std::vector<double>{7.5}));
  EXPECT_EQ(p.vertex_markers, (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(p.vertex_line, (Lines{0, 0, 0}));  // lines of another file: not kept
  EXPECT_EQ(p.segments[2], (std::array<std::uint32_t, 2>{2, 0}));
  EXPECT_EQ(p.segment_line, (Lines{3, 4, 5}));
}

TEST_F(PolyReader, a_segment_referencing_a_vertex_beyond_the_node_file_names_it) {
  const auto node = write("b.node", "2 2 0 0\n1 0 0\n2 1 0\n");
  const auto path = write("b.poly", "0 2 0 0\n1 0\n1 1 3\n0\n");
  expect_parse_error(path, 3,
                     {"segment 1 references vertex 3, which does not exist (vertices are "
                      "numbered 1..2 in " + node + ")"});
}

TEST_F(PolyReader, errors_in_the_node_file_name_the_node_file) {
  const auto node = write("c.node", "2 2 0 0\n1 0 0\n2 1 zz\n");
  const auto path = write("c.poly", "0 2 0 0\n0 0\n0\n");
  expect_parse_error(path, 3, {"vertex 2: y coordinate 'zz' is not a number"}, node);
}

TEST_F(PolyReader, extra_lines_in_the_node_file_are_an_error) {
  const auto node = write("d.node", "1 2 0 0\n1 0 0\n2 1 0\n");
  const auto path = write("d.poly", "0 2 0 0\n0 0\n0\n");
  expect_parse_error(path, 3, {"unexpected content after the 1 vertex", "more vertices than"},
                     node);
}

// ---------------------------------------------------------------------------------------------
// Files that are missing or empty

TEST_F(PolyReader, a_missing_file_is_an_io_error) {
  const auto path = (dir() / "missing.poly").string();
  expect_error<IoError>(path, {"cannot open " + path});
}

TEST_F(PolyReader, a_missing_node_companion_is_an_io_error_that_says_why_it_was_wanted) {
  const auto path = write("lonely.poly", "0 2 0 0\n0 0\n0\n");
  expect_error<IoError>(path, {"cannot open " + (dir() / "lonely.node").string(),
                               path + " announces 0 vertices"});
}

TEST_F(PolyReader, an_empty_file_is_an_input_error) {
  const auto empty = write("empty.poly", "");
  expect_error<InputError>(empty, {empty + ": the file is empty"});
  const auto blank = write("blank.poly", "  \n\t\r\n# only a comment\n\n");
  expect_error<InputError>(blank, {blank + ": the file is empty"});
}

TEST_F(PolyReader, an_empty_node_companion_is_an_input_error) {
  const auto node = write("e.node", "# nothing\n");
  const auto path = write("e.poly", "0 2 0 0\n0 0\n0\n");
  expect_error<InputError>(path, {node + ": the file is empty"});
}

// ---------------------------------------------------------------------------------------------
// Headers

TEST_F(PolyReader, a_3d_header_is_rejected) {
  expect_parse_error(write("3d.poly", "# TetGen\n4 3 0 0\n"), 2,
                     {"dimension must be 2", "'3'", "TetGen"});
}

TEST_F(PolyReader, vertex_header_field_errors_are_named) {
  expect_parse_error(write("a.poly", "4 2 0 2\n"), 1, {"#boundary markers must be 0 or 1", "'2'"});
  expect_parse_error(write("b.poly", "-4 2 0 0\n"), 1,
                     {"bad vertex header", "#vertices '-4' is not a non-negative integer"});
  expect_parse_error(write("c.poly", "4 2 x 0\n"), 1,
                     {"#attributes 'x' is not a non-negative integer"});
  expect_parse_error(write("d.poly", "4 2.0 0 0\n"), 1, {"dimension '2.0'"});
  expect_parse_error(write("e.poly", "4 2 0 0 0\n"), 1, {"bad vertex header", "found 5 fields"});
}

TEST_F(PolyReader, segment_header_field_errors_are_named) {
  const std::string v = "2 2 0 0\n1 0 0\n2 1 0\n";
  expect_parse_error(write("a.poly", v + "1 3\n"), 4,
                     {"bad segment header", "#boundary markers must be 0 or 1", "'3'"});
  expect_parse_error(write("b.poly", v + "one 0\n"), 4,
                     {"bad segment header", "#segments 'one' is not a non-negative integer"});
}

TEST_F(PolyReader, hole_and_region_header_errors_are_named) {
  expect_parse_error(write("a.poly", square("-1\n")), 11,
                     {"bad hole header", "#holes '-1' is not a non-negative integer"});
  expect_parse_error(write("b.poly", square("0\n2.5\n")), 12,
                     {"bad region header", "#regions '2.5' is not a non-negative integer"});
}

// ---------------------------------------------------------------------------------------------
// Vertex lines

TEST_F(PolyReader, a_vertex_line_with_a_missing_field_says_which_fields_were_expected) {
  expect_parse_error(write("a.poly", "2 2 1 1\n1 0 0 3.5 1\n2 1 0 3.5\n"), 3,
                     {"vertex 2: expected 5 fields (id, x, y, 1 attribute, boundary marker), "
                      "found 4"});
}

TEST_F(PolyReader, a_vertex_line_with_an_extra_field_is_rejected) {
  expect_parse_error(write("a.poly", "2 2 0 0\n1 0 0\n2 1 0 1\n"), 3,
                     {"vertex 2: expected 3 fields (id, x, y), found 4"});
}

TEST_F(PolyReader, non_numeric_and_non_finite_vertex_values_are_rejected) {
  expect_parse_error(write("a.poly", "2 2 0 0\n1 0 0\n2 1,5 0\n"), 3,
                     {"vertex 2: x coordinate '1,5' is not a number"});
  expect_parse_error(write("b.poly", "2 2 0 0\n1 0 nan\n2 1 0\n"), 2,
                     {"vertex 1: y coordinate 'nan' is not finite"});
  expect_parse_error(write("c.poly", "2 2 0 0\n1 -inf 0\n2 1 0\n"), 2,
                     {"vertex 1: x coordinate '-inf' is not finite"});
  expect_parse_error(write("d.poly", "1 2 0 0\n1 1e999 0\n"), 2,
                     {"x coordinate '1e999' is not finite"});
  expect_parse_error(write("e.poly", "1 2 2 0\n1 0 0 1 a\n"), 2,
                     {"vertex 1: attribute 2 'a' is not a number"});
  expect_parse_error(write("f.poly", "1 2 0 1\n1 0 0 1.5\n"), 2,
                     {"vertex 1: boundary marker '1.5' is not an integer"});
}

TEST_F(PolyReader, the_first_vertex_id_must_be_zero_or_one) {
  expect_parse_error(write("a.poly", "2 2 0 0\n2 0 0\n3 1 0\n"), 2,
                     {"the first vertex id must be 0 or 1, found '2'"});
  expect_parse_error(write("b.poly", "2 2 0 0\nv1 0 0\n"), 2, {"vertex id 'v1' is not an integer"});
}

TEST_F(PolyReader, vertex_ids_must_be_consecutive) {
  expect_parse_error(write("a.poly", "3 2 0 0\n1 0 0\n2 1 0\n4 0 1\n"), 4,
                     {"vertex id '4' is out of sequence (expected 3; the header at line 1 "
                      "announces 3 vertices)"});
}

TEST_F(PolyReader, fewer_vertex_lines_than_announced_are_caught_at_the_segment_header) {
  // The segment header "3 0" is read as vertex 4, whose id is out of sequence.
  expect_parse_error(write("a.poly", "4 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n"), 5,
                     {"vertex id '3' is out of sequence (expected 4", "announces 4 vertices"});
}

TEST_F(PolyReader, more_vertex_lines_than_announced_are_caught_at_the_segment_header) {
  expect_parse_error(write("a.poly", "2 2 0 0\n1 0 0\n2 1 0\n3 0 1\n1 0\n"), 4,
                     {"expected the segment header '<#segments> <#boundary markers>' after the 2 "
                      "vertices, found 3 fields (more vertices than announced?)"});
}

TEST_F(PolyReader, a_file_truncated_in_the_vertices_says_how_many_were_read) {
  expect_parse_error(write("a.poly", "4 2 0 0\n1 0 0\n2 1 0\n3 0 1\n"), 4,
                     {"unexpected end of file: expected vertex 4 (the header at line 1 announces "
                      "4 vertices, 3 read)"});
  expect_parse_error(write("b.poly", "4 2 0 0\n# nothing else\n"), 2,
                     {"unexpected end of file: expected the first vertex"});
}

// ---------------------------------------------------------------------------------------------
// Segment lines

TEST_F(PolyReader, a_segment_referencing_a_missing_vertex_names_the_valid_range) {
  std::string text = "10 2 0 0\n";
  for (int i = 1; i <= 10; ++i) text += std::to_string(i) + " " + std::to_string(i) + " 0\n";
  text += "3 0\n# segments\n1 1 2\n2 2 3\n# the bad one\n3 3 12\n0\n";  // segment 3: line 17
  const auto path = write("range.poly", text);
  const std::string msg = expect_parse_error(
      path, 17,
      {"segment 3 references vertex 12, which does not exist (vertices are numbered 1..10)"});
  EXPECT_EQ(msg, path + ":17: segment 3 references vertex 12, which does not exist (vertices "
                        "are numbered 1..10)");
}

TEST_F(PolyReader, a_segment_referencing_vertex_zero_in_a_file_numbered_from_one_is_rejected) {
  expect_parse_error(write("a.poly", "2 2 0 0\n1 0 0\n2 1 0\n1 0\n1 0 1\n0\n"), 5,
                     {"segment 1 references vertex 0, which does not exist (vertices are "
                      "numbered 1..2)"});
}

TEST_F(PolyReader, segment_line_errors_are_named) {
  const std::string v = "2 2 0 0\n1 0 0\n2 1 0\n";
  expect_parse_error(write("a.poly", v + "1 1\n1 1 2\n0\n"), 5,
                     {"segment 1: expected 4 fields (id, vertex, vertex, boundary marker), "
                      "found 3"});
  expect_parse_error(write("b.poly", v + "1 0\n1 1 2 3\n0\n"), 5,
                     {"segment 1: expected 3 fields (id, vertex, vertex), found 4"});
  expect_parse_error(write("c.poly", v + "1 0\n1 1 b\n0\n"), 5,
                     {"segment 1: second endpoint 'b' is not an integer vertex number"});
  expect_parse_error(write("d.poly", v + "1 1\n1 1 2 x\n0\n"), 5,
                     {"segment 1: boundary marker 'x' is not an integer"});
  expect_parse_error(write("e.poly", v + "2 0\n1 1 2\n3 2 1\n0\n"), 6,
                     {"segment id '3' is out of sequence (expected 2; the header at line 4 "
                      "announces 2 segments)"});
}

TEST_F(PolyReader, a_file_truncated_around_the_segments_is_rejected) {
  const std::string v = "2 2 0 0\n1 0 0\n2 1 0\n";
  expect_parse_error(write("a.poly", v), 3,
                     {"unexpected end of file: expected the segment header", "after the 2 "
                      "vertices"});
  expect_parse_error(write("b.poly", v + "2 0\n1 1 2\n"), 5,
                     {"unexpected end of file: expected segment 2 (the header at line 4 "
                      "announces 2 segments, 1 read)"});
  expect_parse_error(write("c.poly", v + "1 0\n1 1 2\n"), 5,
                     {"unexpected end of file: expected the number of holes after the 1 "
                      "segment"});
}

TEST_F(PolyReader, more_segment_lines_than_announced_are_caught_at_the_hole_count) {
  expect_parse_error(write("a.poly", square("5 1 3 7\n0\n")), 11,
                     {"expected the number of holes after the 4 segments, found 4 fields (more "
                      "segments than announced?)"});
}

// ---------------------------------------------------------------------------------------------
// Hole and region lines

TEST_F(PolyReader, hole_line_errors_are_named) {
  expect_parse_error(write("a.poly", square("1\n1 0.5\n")), 12,
                     {"hole 1: expected 3 fields (id, x, y), found 2"});
  expect_parse_error(write("b.poly", square("1\n1 0.5 inf\n")), 12,
                     {"hole 1: y coordinate 'inf' is not finite"});
  expect_parse_error(write("c.poly", square("2\n1 0.5 0.5\n")), 12,
                     {"unexpected end of file: expected hole 2 (the header at line 11 announces "
                      "2 holes, 1 read)"});
  expect_parse_error(write("d.poly", square("1\n2 0.5 0.5\n")), 12,
                     {"hole id '2' is out of sequence (expected 1"});
}

TEST_F(PolyReader, more_hole_lines_than_announced_are_caught_at_the_region_count) {
  expect_parse_error(write("a.poly", square("1\n1 0.5 0.5\n2 0.5 0.5\n")), 13,
                     {"expected the number of regional attributes and/or area constraints after "
                      "the 1 hole, found 3 fields (more holes than announced?)"});
}

TEST_F(PolyReader, region_line_errors_are_named) {
  expect_parse_error(write("a.poly", square("0\n1\n1 0.5\n")), 13,
                     {"region 1: expected 3 to 5 fields (id, x, y[, attribute[, maximum area]]), "
                      "found 2"});
  expect_parse_error(write("b.poly", square("0\n1\n1 0.5 0.5 1 2 3\n")), 13,
                     {"region 1: expected 3 to 5 fields", "found 6"});
  expect_parse_error(write("c.poly", square("0\n1\n1 0.5 0.5 1 big\n")), 13,
                     {"region 1: maximum area 'big' is not a number"});
  expect_parse_error(write("d.poly", square("0\n1\n1 0.5 0.5 nan\n")), 13,
                     {"region 1: regional attribute 'nan' is not finite"});
  expect_parse_error(write("e.poly", square("0\n2\n1 0.5 0.5\n")), 13,
                     {"unexpected end of file: expected region 2 (the header at line 12 "
                      "announces 2 regions, 1 read)"});
}

TEST_F(PolyReader, content_after_the_regions_is_an_error) {
  expect_parse_error(write("a.poly", square("0\n1\n1 0.5 0.5 1 1\n2 0.5 0.5 1 1\n")), 14,
                     {"unexpected content after the 1 region (the header at line 12 announces 1 "
                      "region; more regions than announced?)"});
}

}  // namespace
