// Tests of treemesh::io::read_points: every format's happy path and every error path (with the
// message checked), plus a pass over the shared point corpus when it is present.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>

#include "support/paths.h"
#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/io/point_reader.h"

namespace {

namespace fs = std::filesystem;
using treemesh::InputError;
using treemesh::IoError;
using treemesh::ParameterError;
using treemesh::ParseError;
using treemesh::io::PointSet;
using treemesh::io::read_points;

class PointReader : public treemesh::testing::TempDirTest {
 protected:
  /// Expects a ParseError at `line` whose message is "PATH:LINE: ..." and contains every word.
  static void expect_parse_error(const std::string& path, std::size_t line,
                                 std::initializer_list<const char*> words) {
    try {
      read_points(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), line) << msg;
      EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ": "), std::string::npos) << msg;
      for (const char* w : words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected ParseError, got: " << e.what();
    }
  }

  /// Expects an exception of type E that is not a ParseError; returns its message after
  /// checking that it contains every word.
  template <class E>
  static std::string expect_error(const std::string& path,
                                  std::initializer_list<const char*> words) {
    try {
      read_points(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const ParseError& e) {
      ADD_FAILURE() << "unexpected ParseError: " << e.what();
      return e.what();
    } catch (const E& e) {
      const std::string msg = e.what();
      for (const char* w : words)
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
      return msg;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
    return "";
  }
};

void expect_point(const PointSet& ps, std::size_t i, double x, double y, double z) {
  ASSERT_LT(i, ps.points.size());
  EXPECT_DOUBLE_EQ(ps.points[i][0], x) << "point " << i;
  EXPECT_DOUBLE_EQ(ps.points[i][1], y) << "point " << i;
  EXPECT_DOUBLE_EQ(ps.points[i][2], z) << "point " << i;
}

/// Binary PLY payload builder with a chosen byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_(big_endian) {}
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    s_.append(b, sizeof(T));
    return *this;
  }
  const std::string& str() const { return s_; }

 private:
  bool big_;
  std::string s_;
};

// ---------------------------------------------------------------------------------------------
// .xyz / .txt

TEST_F(PointReader, Xyz2DWithCommentsAndBlankLines) {
  const auto p = write("a.xyz",
                       "# a comment line\n"
                       "0 0\n"
                       "\n"
                       "1.5\t-2e1   # trailing comment\n"
                       "   \n"
                       "+3 .25\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 2);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 0, 0, 0, 0);
  expect_point(ps, 1, 1.5, -20, 0);
  expect_point(ps, 2, 3, 0.25, 0);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{2, 4, 6}));
}

TEST_F(PointReader, Xyz3DTxtWithCrlfAndUppercaseExtension) {
  const auto p = write("b.TXT", "1 2 3\r\n-4 5.5 6e-1\r\n4e-320 0 -0\r\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 0, 1, 2, 3);
  expect_point(ps, 1, -4, 5.5, 0.6);
  EXPECT_GT(ps.points[2][0], 0.0);  // subnormal, not rejected
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{1, 2, 3}));
}

TEST_F(PointReader, XyzExtraColumnsIgnoredWhenEveryLineHasThem) {
  const auto p = write("normals.xyz", "1 2 3 0 0 1\n4 5 6 0 1 0\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 1, 4, 5, 6);
}

TEST_F(PointReader, XyzNonNumericToken) {
  expect_parse_error(write("bad.xyz", "1 2\n3 4\n5 abc\n"), 3,
                     {"column 2", "'abc'", "not a number"});
}

TEST_F(PointReader, XyzTrailingGarbageInNumber) {
  expect_parse_error(write("bad.xyz", "1 2\n3 4,5\n"), 2, {"column 2", "'4,5'", "not a number"});
}

TEST_F(PointReader, XyzTooFewColumns) {
  expect_parse_error(write("one.xyz", "# header\n7\n"), 2, {"columns", "found 1", "'7'"});
}

TEST_F(PointReader, XyzInconsistentColumns) {
  expect_parse_error(write("mixed.xyz", "1 2\n3 4\n5 6 7\n"), 3,
                     {"inconsistent columns", "found 3", "line 1 has 2"});
}

TEST_F(PointReader, XyzMoreColumnsOnOneLine) {
  expect_parse_error(write("mixed.xyz", "1 2 3\n1 2 3 4\n"), 2,
                     {"inconsistent columns", "found 4"});
}

TEST_F(PointReader, XyzNaN) {
  expect_parse_error(write("nan.xyz", "1 2 3\nnan 2 3\n"), 2, {"column 1", "non-finite", "'nan'"});
}

TEST_F(PointReader, XyzInfinity) {
  expect_parse_error(write("inf.xyz", "1 2 3\n1 2 -inf\n"), 2,
                     {"column 3", "non-finite", "'-inf'"});
}

TEST_F(PointReader, XyzOverflowIsNonFinite) {
  expect_parse_error(write("big.xyz", "1 1e999\n"), 1, {"column 2", "non-finite", "'1e999'"});
}

TEST_F(PointReader, EmptyFile) {
  const auto p = write("empty.xyz", "");
  expect_error<InputError>(p, {p.c_str(), "empty"});
}

TEST_F(PointReader, WhitespaceOnlyFileIsEmpty) {
  const auto p = write("blank.csv", "  \n\n\t\n");
  expect_error<InputError>(p, {p.c_str(), "empty"});
}

TEST_F(PointReader, CommentsOnlyHasNoPoints) {
  const auto p = write("comments.xyz", "# nothing\n# here\n");
  expect_error<InputError>(p, {p.c_str(), "no points"});
}

// ---------------------------------------------------------------------------------------------
// General errors

TEST_F(PointReader, MissingFile) {
  const std::string p = (dir() / "does_not_exist.xyz").string();
  expect_error<IoError>(p, {p.c_str(), "cannot open", std::strerror(ENOENT)});
}

TEST_F(PointReader, DirectoryIsAnIoError) {
  fs::create_directories(dir() / "dir.xyz");
  const std::string p = (dir() / "dir.xyz").string();
  expect_error<IoError>(p, {p.c_str()});
}

TEST_F(PointReader, UnknownExtension) {
  const auto p = write("points.foo", "1 2\n");
  expect_error<ParameterError>(p, {p.c_str(), "unknown extension", "'.foo'", ".xyz"});
}

TEST_F(PointReader, NoExtension) {
  const auto p = write("points", "1 2\n");
  expect_error<ParameterError>(p, {p.c_str(), "unknown extension"});
}

TEST_F(PointReader, UnknownExtensionCheckedBeforeOpening) {
  const std::string p = (dir() / "missing.obj").string();
  expect_error<ParameterError>(p, {"unknown extension", "'.obj'"});
}

// ---------------------------------------------------------------------------------------------
// .csv

TEST_F(PointReader, CsvWithoutHeader2D) {
  const auto p = write("a.csv", "# exported\n1, 2\n 3 ,\t4 \n\n-5,6.5\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 2);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 1, 3, 4, 0);
  expect_point(ps, 2, -5, 6.5, 0);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{2, 3, 5}));
}

TEST_F(PointReader, CsvWithoutHeader3DSemicolon) {
  const auto p = write("b.csv", "1;2;3\r\n4;5;6\r\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 1, 4, 5, 6);
}

TEST_F(PointReader, CsvHeaderSelectsColumnsInAnyOrder) {
  const auto p = write("h.csv", "id; Z ;\"X\";y;label\n7;3;1;2;first\n8;6;4;5;\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 0, 1, 2, 3);
  expect_point(ps, 1, 4, 5, 6);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{2, 3}));
}

TEST_F(PointReader, CsvHeader2D) {
  const auto p = write("h2.csv", "x,y,weight\n1,2,0.5\n3,4,0.5\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 2);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 1, 3, 4, 0);
}

TEST_F(PointReader, CsvHeaderWithoutXY) {
  expect_parse_error(write("h.csv", "# c\na,b,c\n1,2,3\n"), 2, {"header", "'a,b,c'", "x and y"});
}

TEST_F(PointReader, CsvHeaderWithDuplicateColumn) {
  expect_parse_error(write("h.csv", "x,y,x\n1,2,3\n"), 1, {"header", "'x'", "twice"});
}

TEST_F(PointReader, CsvHeaderOnlyHasNoPoints) {
  const auto p = write("h.csv", "x,y,z\n");
  expect_error<InputError>(p, {p.c_str(), "no points"});
}

TEST_F(PointReader, CsvTooManyColumnsWithoutHeader) {
  expect_parse_error(write("c.csv", "1,2,3,4\n"), 1, {"columns", "found 4", "header"});
}

TEST_F(PointReader, CsvInconsistentColumns) {
  expect_parse_error(write("c.csv", "1,2,3\n4,5\n"), 2,
                     {"inconsistent columns", "found 2", "line 1"});
}

TEST_F(PointReader, CsvDataLineDiffersFromHeader) {
  expect_parse_error(write("c.csv", "x,y\n1,2\n\n3,4,5\n"), 4, {"inconsistent columns", "header"});
}

TEST_F(PointReader, CsvNonNumericField) {
  expect_parse_error(write("c.csv", "x;y\n1;2\n3;four\n"), 3,
                     {"column 2", "'four'", "not a number"});
}

TEST_F(PointReader, CsvEmptyField) {
  expect_parse_error(write("c.csv", "1,2\n3,\n"), 2, {"column 2", "''", "not a number"});
}

TEST_F(PointReader, CsvNotSeparated) {
  expect_parse_error(write("c.csv", "1 2\n3 4\n"), 1, {"separated", "found 1"});
}

TEST_F(PointReader, CsvNaN) {
  expect_parse_error(write("c.csv", "x,y\n1,2\nNaN,2\n"), 3, {"column 1", "non-finite", "'NaN'"});
}

TEST_F(PointReader, CsvInfinity) {
  expect_parse_error(write("c.csv", "1,2,inf\n"), 1, {"column 3", "non-finite", "'inf'"});
}

// ---------------------------------------------------------------------------------------------
// .node

TEST_F(PointReader, NodeNumberedFromOneWithMarkers) {
  const auto p = write("a.node",
                       "# Triangle node file\n"
                       "3  2  0  1\n"
                       "1  0.0  0.0  1\n"
                       "# interior\n"
                       "2  1.0  0.5  0   # comment\n"
                       "3  2.0  -1   1\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 2);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 1, 1, 0.5, 0);
  expect_point(ps, 2, 2, -1, 0);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{3, 5, 6}));
}

TEST_F(PointReader, NodeNumberedFromZero3DWithAttributes) {
  const auto p = write("b.node", "2 3 2 0\n0 1 2 3 0.5 7\n1 4 5 6 0.5 8\n# trailing comment\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 0, 1, 2, 3);
  expect_point(ps, 1, 4, 5, 6);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{2, 3}));
}

TEST_F(PointReader, NodeShortHeaderDefaultsToNoAttributes) {
  const PointSet ps = read_points(write("c.node", "2 2\n1 0 0\n2 1 1\n"));
  EXPECT_EQ(ps.points.size(), 2u);
}

TEST_F(PointReader, NodeIdsNotConsecutive) {
  expect_parse_error(write("gap.node", "3 2 0 0\n1 0 0\n2 1 1\n4 2 2\n"), 4,
                     {"'4'", "sequence", "expected 3"});
}

TEST_F(PointReader, NodeFirstIdMustBeZeroOrOne) {
  expect_parse_error(write("first.node", "2 2 0 0\n5 0 0\n6 1 1\n"), 2, {"first point id", "'5'"});
}

TEST_F(PointReader, NodeNonIntegerId) {
  expect_parse_error(write("id.node", "1 2 0 0\n1.5 0 0\n"), 2, {"column 1", "'1.5'", "integer"});
}

TEST_F(PointReader, NodeFewerPointsThanAnnounced) {
  expect_parse_error(write("short.node", "4 2 0 0\n1 0 0\n2 1 1\n\n# end\n"), 5,
                     {"fewer points", "2 of 4"});
}

TEST_F(PointReader, NodeMorePointsThanAnnounced) {
  expect_parse_error(write("long.node", "1 2 0 0\n1 0 0\n2 1 1\n"), 3,
                     {"more points", "1 announced"});
}

TEST_F(PointReader, NodeZeroPoints) {
  const auto p = write("zero.node", "0 2 0 0\n");
  expect_error<InputError>(p, {p.c_str(), "no points"});
}

TEST_F(PointReader, NodeCommentsOnly) {
  const auto p = write("none.node", "# nothing\n");
  expect_error<InputError>(p, {p.c_str(), "no points"});
}

TEST_F(PointReader, NodeBadDimension) {
  expect_parse_error(write("dim.node", "# c\n2 4 0 0\n"), 2, {"header", "dimension", "4"});
}

TEST_F(PointReader, NodeBadHeaderToken) {
  expect_parse_error(write("hdr.node", "many 2 0 0\n"), 1, {"header", "#points", "'many'"});
}

TEST_F(PointReader, NodeHeaderTooManyFields) {
  expect_parse_error(write("hdr.node", "2 2 0 0 9\n"), 1, {"header", "found 5 fields"});
}

TEST_F(PointReader, NodeMissingMarkerColumn) {
  expect_parse_error(write("col.node", "2 2 0 1\n1 0 0 1\n2 1 1\n"), 3,
                     {"expected 4 columns", "found 3"});
}

TEST_F(PointReader, NodeMissingZ) {
  expect_parse_error(write("col.node", "1 3 0 0\n1 0 0\n"), 2, {"expected 4 columns", "found 3"});
}

TEST_F(PointReader, NodeNonNumericCoordinate) {
  expect_parse_error(write("coord.node", "1 2 0 0\n1 0 y\n"), 2,
                     {"column 3", "'y'", "not a number"});
}

TEST_F(PointReader, NodeNonNumericAttribute) {
  expect_parse_error(write("attr.node", "1 2 1 0\n1 0 0 q\n"), 2,
                     {"column 4", "'q'", "not a number"});
}

TEST_F(PointReader, NodeInfinity) {
  expect_parse_error(write("inf.node", "1 2 0 0\n1 inf 0\n"), 2,
                     {"column 2", "non-finite", "'inf'"});
}

// ---------------------------------------------------------------------------------------------
// .ply ascii

const char* const kAsciiHeader3D =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by a test\n"
    "element vertex 3\n"
    "property float x\n"
    "property float y\n"
    "property float z\n"
    "property list uchar int tags\n"
    "property uchar red\n"
    "element face 1\n"
    "property list uchar int vertex_indices\n"
    "end_header\n";

TEST_F(PointReader, PlyAsciiWithListPropertyAndFaces) {
  const auto p = write("a.ply", std::string(kAsciiHeader3D) +
                                    "0 0 0 2 5 6 255\n"
                                    "1 0 0.5 0 128\n"
                                    "0 1 -2 1 9 0\n"
                                    "3 0 1 2\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 1, 1, 0, 0.5);
  expect_point(ps, 2, 0, 1, -2);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{13, 14, 15}));
}

TEST_F(PointReader, PlyAscii2DFacesBeforeVertices) {
  const auto p = write("b.ply",
                       "ply\r\nformat ascii 1.0\r\n"
                       "element face 2\r\nproperty list uchar int vertex_indices\r\n"
                       "element vertex 2\r\nproperty double y\r\nproperty double x\r\n"
                       "end_header\r\n"
                       "3 0 1 2\r\n"
                       "4 0 1 2 3\r\n"
                       "2.5 1\r\n"
                       "-1 7\r\n");
  const PointSet ps = read_points(p);
  EXPECT_EQ(ps.dim, 2);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 0, 1, 2.5, 0);
  expect_point(ps, 1, 7, -1, 0);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{11, 12}));
}

TEST_F(PointReader, PlyAsciiFewerVertices) {
  expect_parse_error(write("short.ply", std::string(kAsciiHeader3D) + "0 0 0 0 1\n1 1 1 0 1\n"), 14,
                     {"fewer points", "2 of 3"});
}

TEST_F(PointReader, PlyAsciiTooFewValues) {
  expect_parse_error(write("few.ply", std::string(kAsciiHeader3D) + "0 0 0 0 1\n1 1 1 0\n"), 14,
                     {"vertex 1", "too few values"});
}

TEST_F(PointReader, PlyAsciiTooManyValues) {
  expect_parse_error(write("many.ply", std::string(kAsciiHeader3D) + "0 0 0 1 4 1 9\n"), 13,
                     {"vertex 0", "too many values", "expected 6, found 7"});
}

TEST_F(PointReader, PlyAsciiNonNumeric) {
  expect_parse_error(write("nn.ply", std::string(kAsciiHeader3D) + "0 zero 0 0 1\n"), 13,
                     {"column 2", "'zero'", "not a number"});
}

TEST_F(PointReader, PlyAsciiNaN) {
  expect_parse_error(write("nan.ply", std::string(kAsciiHeader3D) + "0 0 0 0 1\n0 0 nan 0 1\n"), 14,
                     {"column 3", "non-finite", "'nan'"});
}

TEST_F(PointReader, PlyAsciiBadListLength) {
  expect_parse_error(write("list.ply", std::string(kAsciiHeader3D) + "0 0 0 -1 1\n"), 13,
                     {"vertex 0", "list length", "'-1'"});
}

TEST_F(PointReader, PlyZeroVertices) {
  const auto p = write("zero.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                   "property float y\nend_header\n");
  expect_error<InputError>(p, {p.c_str(), "no points"});
}

// .ply header errors

TEST_F(PointReader, PlyHeaderMissingMagic) {
  expect_parse_error(write("magic.ply", "format ascii 1.0\nend_header\n"), 1,
                     {"bad PLY header", "'ply'"});
}

TEST_F(PointReader, PlyHeaderUnknownFormat) {
  expect_parse_error(write("fmt.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"), 2,
                     {"bad PLY header", "unknown format", "'binary_middle_endian'"});
}

TEST_F(PointReader, PlyHeaderUnknownType) {
  expect_parse_error(write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                       "property float128 x\nend_header\n"),
                     4, {"bad PLY header", "unknown property type", "'float128'"});
}

TEST_F(PointReader, PlyHeaderFloatListCount) {
  expect_parse_error(write("cnt.ply", "ply\nformat ascii 1.0\nelement face 1\n"
                                      "property list float int vertex_indices\nend_header\n"),
                     4, {"bad PLY header", "'float'", "integer"});
}

TEST_F(PointReader, PlyHeaderPropertyBeforeElement) {
  expect_parse_error(write("prop.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n"), 3,
                     {"bad PLY header", "before any element"});
}

TEST_F(PointReader, PlyHeaderNoEndHeader) {
  const std::string text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n";
  expect_parse_error(write("end.ply", text), 4, {"bad PLY header", "end_header"});
}

TEST_F(PointReader, PlyHeaderNoVertexElement) {
  expect_parse_error(write("nov.ply", "ply\nformat ascii 1.0\nelement face 0\n"
                                      "property list uchar int vertex_indices\nend_header\n"),
                     5, {"bad PLY header", "no vertex element"});
}

TEST_F(PointReader, PlyHeaderNoY) {
  expect_parse_error(write("noy.ply", "ply\nformat ascii 1.0\ncomment c\nelement vertex 1\n"
                                      "property float x\nproperty float z\nend_header\n1 2\n"),
                     4, {"bad PLY header", "x and y"});
}

TEST_F(PointReader, PlyHeaderBadCount) {
  expect_parse_error(write("cnt.ply", "ply\nformat ascii 1.0\nelement vertex lots\nend_header\n"),
                     3, {"bad PLY header", "'lots'"});
}

TEST_F(PointReader, PlyHeaderUnknownKeyword) {
  expect_parse_error(write("kw.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n"), 3,
                     {"bad PLY header", "unknown keyword", "'elemnt'"});
}

TEST_F(PointReader, PlyHeaderListCoordinate) {
  expect_parse_error(write("lx.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                     "property list uchar float x\nproperty float y\nend_header\n"),
                     4, {"bad PLY header", "'x'", "list"});
}

// ---------------------------------------------------------------------------------------------
// .ply binary

/// A binary PLY: double x, y, z, a uchar, a list in the vertex element; then a face element.
std::string binary_ply_double(bool big) {
  const std::string format = big ? "binary_big_endian" : "binary_little_endian";
  std::string h = "ply\nformat " + format + " 1.0\n"
                  "comment test\n"
                  "element vertex 3\n"
                  "property double x\nproperty double y\nproperty double z\n"
                  "property uchar quality\n"
                  "property list uint8 int32 tags\n"
                  "element face 2\n"
                  "property list uchar int vertex_indices\n"
                  "property float area\n"
                  "end_header\n";
  Bytes b(big);
  b.put(0.5).put(-1.25).put(3.0).put<std::uint8_t>(10);
  b.put<std::uint8_t>(2).put<std::int32_t>(7).put<std::int32_t>(8);
  b.put(1e-3).put(2e10).put(-0.0).put<std::uint8_t>(20).put<std::uint8_t>(0);
  b.put(-7.0).put(8.0).put(9.0).put<std::uint8_t>(30).put<std::uint8_t>(1).put<std::int32_t>(-1);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put(1.5f);
  b.put<std::uint8_t>(4).put<std::int32_t>(0).put<std::int32_t>(1);
  b.put<std::int32_t>(2).put<std::int32_t>(2).put(2.5f);
  return h + b.str();
}

TEST_F(PointReader, PlyBinaryLittleEndianDouble) {
  const PointSet ps = read_points(write("le.ply", binary_ply_double(false)));
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 0, 0.5, -1.25, 3.0);
  expect_point(ps, 1, 1e-3, 2e10, 0.0);
  expect_point(ps, 2, -7, 8, 9);
  EXPECT_EQ(ps.lines, (std::vector<std::size_t>{0, 0, 0}));
}

TEST_F(PointReader, PlyBinaryBigEndianDouble) {
  const PointSet ps = read_points(write("be.ply", binary_ply_double(true)));
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 0, 0.5, -1.25, 3.0);
  expect_point(ps, 2, -7, 8, 9);
}

/// A binary PLY with float coordinates and a list element both before and after the vertices.
std::string binary_ply_float(bool big, int vertices_written) {
  const std::string format = big ? "binary_big_endian" : "binary_little_endian";
  std::string h = "ply\nformat " + format + " 1.0\n"
                  "element edge 2\n"
                  "property list ushort uint pair\n"
                  "element vertex 3\n"
                  "property float32 x\nproperty int16 id\nproperty float32 y\nproperty float z\n"
                  "element face 1\n"
                  "property list uchar int vertex_indices\n"
                  "end_header\n";
  Bytes b(big);
  b.put<std::uint16_t>(2).put<std::uint32_t>(0).put<std::uint32_t>(1);
  b.put<std::uint16_t>(1).put<std::uint32_t>(2);
  const float v[3][3] = {{1.5f, 2.5f, -3.5f}, {0.25f, 0, 4}, {-1, -2, 1e30f}};
  for (int i = 0; i < vertices_written; ++i)
    b.put(v[i][0]).put<std::int16_t>(static_cast<std::int16_t>(-i)).put(v[i][1]).put(v[i][2]);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  return h + b.str();
}

TEST_F(PointReader, PlyBinaryBigEndianFloatWithElementsBeforeAndAfter) {
  const PointSet ps = read_points(write("bef.ply", binary_ply_float(true, 3)));
  EXPECT_EQ(ps.dim, 3);
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 0, 1.5, 2.5, -3.5);
  expect_point(ps, 1, 0.25, 0, 4);
  expect_point(ps, 2, -1, -2, static_cast<double>(1e30f));
}

TEST_F(PointReader, PlyBinaryLittleEndianFloatWithElementsBeforeAndAfter) {
  const PointSet ps = read_points(write("lef.ply", binary_ply_float(false, 3)));
  ASSERT_EQ(ps.points.size(), 3u);
  expect_point(ps, 0, 1.5, 2.5, -3.5);
  expect_point(ps, 2, -1, -2, static_cast<double>(1e30f));
}

TEST_F(PointReader, PlyBinaryIntegerTypes2D) {
  // Every scalar type once; x and y are integers, no z: a 2D point set.
  const std::string h =
      "ply\nformat binary_little_endian 1.0\n"
      "element vertex 2\n"
      "property char a\nproperty uchar b\nproperty short c\nproperty ushort d\n"
      "property int x\nproperty uint e\nproperty float f\nproperty double g\n"
      "property int8 h\nproperty uint8 i\nproperty uint16 y\nproperty int32 j\n"
      "property uint32 k\nproperty float64 l\n"
      "end_header\n";
  Bytes b(false);
  for (int v = 0; v < 2; ++v)
    b.put<std::int8_t>(-1).put<std::uint8_t>(2).put<std::int16_t>(-3).put<std::uint16_t>(4)
        .put<std::int32_t>(v == 0 ? -100000 : 7).put<std::uint32_t>(6).put(7.0f).put(8.0)
        .put<std::int8_t>(9).put<std::uint8_t>(10).put<std::uint16_t>(v == 0 ? 65535 : 3)
        .put<std::int32_t>(12).put<std::uint32_t>(13).put(14.0);
  const PointSet ps = read_points(write("ints.ply", h + b.str()));
  EXPECT_EQ(ps.dim, 2);
  ASSERT_EQ(ps.points.size(), 2u);
  expect_point(ps, 0, -100000, 65535, 0);
  expect_point(ps, 1, 7, 3, 0);
}

TEST_F(PointReader, PlyBinaryTruncatedInVertices) {
  std::string s = binary_ply_float(true, 3);
  s.resize(s.size() - 20);  // the face and part of vertex 2
  const auto p = write("trunc.ply", s);
  expect_parse_error(p, 0, {"truncated", "vertex 2 of 3"});
}

TEST_F(PointReader, PlyBinaryFewerVerticesThanAnnounced) {
  // Only one vertex written and nothing after it.
  std::string s = binary_ply_float(false, 1);
  s.resize(s.size() - 13);  // drop the face
  expect_parse_error(write("few.ply", s), 0, {"truncated", "vertex 1 of 3", "fewer points"});
}

TEST_F(PointReader, PlyBinaryTruncatedBeforeVertices) {
  std::string s = binary_ply_float(false, 3);
  s.resize(s.find("end_header\n") + 11 + 6);  // inside the first edge's list
  expect_parse_error(write("edge.ply", s), 0, {"truncated", "'edge'", "item 0 of 2"});
}

TEST_F(PointReader, PlyBinaryTruncatedFixedElementBeforeVertices) {
  const std::string h = "ply\nformat binary_little_endian 1.0\n"
                        "element camera 2\nproperty double f\n"
                        "element vertex 1\nproperty float x\nproperty float y\nend_header\n";
  expect_parse_error(write("cam.ply", h + Bytes(false).put(1.0).str()), 0,
                     {"truncated", "'camera'"});
}

TEST_F(PointReader, PlyBinaryNaN) {
  const std::string h = "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty float x\n"
                        "property float y\nend_header\n";
  Bytes b(true);
  b.put(1.0f).put(2.0f).put(std::numeric_limits<float>::quiet_NaN()).put(0.0f);
  expect_parse_error(write("nan.ply", h + b.str()), 0, {"vertex 1", "non-finite", "x"});
}

TEST_F(PointReader, PlyBinaryInfinity) {
  const std::string h = "ply\nformat binary_little_endian 1.0\n"
                        "element vertex 1\nproperty double x\n"
                        "property double y\nproperty double z\nend_header\n";
  Bytes b(false);
  b.put(1.0).put(2.0).put(-std::numeric_limits<double>::infinity());
  expect_parse_error(write("inf.ply", h + b.str()), 0, {"vertex 0", "non-finite", "z"});
}

// ---------------------------------------------------------------------------------------------
// Shared corpus

/// The count a .node or .ply header announces; 0 for other formats.
std::size_t announced_count(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string line;
  const std::string ext = p.extension().string();
  while (std::getline(in, line)) {
    if (ext == ".node") {
      const auto hash = line.find('#');
      std::istringstream ss(line.substr(0, hash));
      std::size_t n = 0;
      if (ss >> n) return n;
    } else if (ext == ".ply") {
      std::istringstream ss(line);
      std::string a, b;
      std::size_t n = 0;
      if (ss >> a >> b >> n && a == "element" && b == "vertex") return n;
      if (line.rfind("end_header", 0) == 0) break;
    } else {
      break;
    }
  }
  return 0;
}

TEST(PointReaderCorpus, ReadsEveryPointFile) {
  const fs::path root = fs::path(treemesh::testing::shared_dir()) / "corpus";
  if (!fs::is_directory(root / "points2d")) GTEST_SKIP() << "no corpus at " << root;
  int files = 0;
  for (const char* sub : {"points2d", "points3d"}) {
    if (!fs::is_directory(root / sub)) continue;
    for (const auto& entry : fs::directory_iterator(root / sub)) {
      if (!entry.is_regular_file()) continue;
      const fs::path& p = entry.path();
      SCOPED_TRACE(p.string());
      ++files;
      PointSet ps;
      ASSERT_NO_THROW(ps = read_points(p.string()));
      EXPECT_GT(ps.points.size(), 0u);
      EXPECT_EQ(ps.points.size(), ps.lines.size());
      EXPECT_EQ(ps.dim, std::string(sub) == "points2d" ? 2 : 3);
      if (const std::size_t n = announced_count(p); n > 0) {
        EXPECT_EQ(ps.points.size(), n);
      }
      for (const auto& q : ps.points) {
        ASSERT_TRUE(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]));
        if (ps.dim == 2) {
          ASSERT_EQ(q[2], 0.0);
        }
      }
    }
  }
  EXPECT_GT(files, 0);
}

}  // namespace
