// Reader for Triangle's .poly format (and its .node companion when the .poly lists no vertices),
// after Triangle's readnodes()/readholes() (triangle.c, J. R. Shewchuk). Differences from
// Triangle, all deliberate and listed in poly_reader.h: every data line must have exactly the
// columns its header announces, ids must run consecutively from the first vertex id, the number
// of holes is required but the regions section is optional, and a region line may omit its
// attribute (0, no constraint). A region line `id x y v` uses v as attribute and area (Triangle).
// The whole file is read into memory and parsed with std::string_view and std::from_chars.

#include "treemesh/io/poly_reader.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/io/text_tokens.h"

namespace treemesh::io {

namespace {

using mesh::Pslg;
using std::string_view;

using detail::in_quotes;
using detail::parse_double;
using detail::parse_int;

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// ---------------------------------------------------------------------------------------------
// Record reader: the non-blank, comment-stripped lines of one file, split into fields.

class Records {
 public:
  Records(std::string file, std::string text)
      : file_(std::move(file)), text_(std::move(text)), cur_(text_) {}
  Records(const Records&) = delete;  // cur_ points into text_
  Records& operator=(const Records&) = delete;

  const std::string& file() const { return file_; }
  std::size_t line() const { return cur_.line(); }

  /// The next record's fields into `tok`; false at the end of the file.
  bool next(std::vector<string_view>& tok) { return cur_.next_fields(tok); }

  /// Like next(), but the end of the file is an error naming what was expected.
  void expect(std::vector<string_view>& tok, const std::string& expected) {
    if (!next(tok)) fail(line(), "unexpected end of file: expected " + expected);
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw ParseError(file_, line, what);
  }

  /// True when the text is nothing but blanks and comments.
  bool blank() const {
    detail::LineCursor copy = cur_;
    std::vector<string_view> tok;
    return !copy.next_fields(tok);
  }

  /// A coordinate (or other real) field: a finite number.
  double real(string_view tok, const std::string& what) const {
    const auto v = parse_double(tok);
    if (!v) fail(line(), what + " " + in_quotes(tok) + " is not a number");
    if (!std::isfinite(*v)) fail(line(), what + " " + in_quotes(tok) + " is not finite");
    return *v;
  }

  /// A boundary marker: an integer that fits in int.
  int marker(string_view tok, const std::string& what) const {
    const auto v = parse_int(tok);
    if (!v || *v < INT_MIN || *v > INT_MAX)
      fail(line(), what + " " + in_quotes(tok) + " is not an integer");
    return static_cast<int>(*v);
  }

  /// A count in a header: a non-negative integer.
  std::size_t count(string_view tok, const std::string& header, const char* field) const {
    const auto v = parse_int(tok);
    if (!v || *v < 0)
      fail(line(), "bad " + header + ": " + field + " " + in_quotes(tok) +
                        " is not a non-negative integer");
    return static_cast<std::size_t>(*v);
  }

 private:
  std::string file_;
  std::string text_;
  detail::LineCursor cur_;
};

// ---------------------------------------------------------------------------------------------
// Parsing state shared by the sections

struct Numbering {
  std::optional<long long> base;  // set by the first id of the file (0 or 1)

  /// Checks the id of the k-th (0-based) record of a section: an integer, 0 or 1 for the very
  /// first record of the file, then consecutive. `announced` describes the section header.
  void check(Records& r, string_view tok, std::size_t k, const char* element,
             const std::string& announced) {
    const auto id = parse_int(tok);
    if (!id)
      r.fail(r.line(), std::string(element) + " id " + in_quotes(tok) + " is not an integer");
    if (!base) {
      if (*id != 0 && *id != 1)
        r.fail(r.line(), std::string("the first ") + element + " id must be 0 or 1, found " +
                             in_quotes(tok));
      base = *id;
    }
    const long long expected = *base + static_cast<long long>(k);
    if (*id != expected)
      r.fail(r.line(), std::string(element) + " id " + in_quotes(tok) +
                           " is out of sequence (expected " + std::to_string(expected) + "; " +
                           announced + ")");
  }

  /// The file's number of the k-th (0-based) record, once the base is known.
  long long number(std::size_t k) const { return base.value_or(0) + static_cast<long long>(k); }

  /// "vertex 7", or "the first vertex" while the base is not known yet.
  std::string ordinal(std::size_t k, const char* element) const {
    if (!base) return std::string("the first ") + element;
    return std::string(element) + " " + std::to_string(number(k));
  }

  /// Reads the k-th (0-based) record of a section into `tok` (the end of the file is an error
  /// naming it) and checks its id; returns its name for messages ("vertex 7").
  std::string record(Records& r, std::vector<string_view>& tok, std::size_t k,
                     const char* element, const std::string& announced) {
    r.expect(tok, ordinal(k, element) + " (" + announced + ", " + std::to_string(k) + " read)");
    check(r, tok[0], k, element, announced);
    return std::string(element) + " " + std::to_string(number(k));
  }
};

/// "the header at line 3 announces 29 vertices"
std::string announces(std::size_t line, std::size_t n, const char* one, const char* many) {
  return "the header at line " + std::to_string(line) + " announces " + plural(n, one, many);
}

// ---------------------------------------------------------------------------------------------
// Vertices: the same header and lines in .poly and .node

struct VertexHeader {
  std::size_t count = 0;
  std::size_t attributes = 0;
  bool markers = false;
  std::size_t line = 0;
};

/// Parses "<#vertices> [<dim> [<#attributes> [<#markers>]]]" (Triangle's defaults: 2, 0, 0).
VertexHeader vertex_header(Records& r, const std::vector<string_view>& tok) {
  static const std::string kHeader = "vertex header";
  VertexHeader h;
  h.line = r.line();
  if (tok.size() > 4)
    r.fail(r.line(), "bad vertex header: expected '<#vertices> <dimension> <#attributes> "
                     "<#boundary markers>', found " + std::to_string(tok.size()) + " fields");
  h.count = r.count(tok[0], kHeader, "#vertices");
  if (tok.size() > 1) {
    const std::size_t dim = r.count(tok[1], kHeader, "dimension");
    if (dim != 2)
      r.fail(r.line(), "bad vertex header: the dimension must be 2, found " + in_quotes(tok[1]) +
                           " (a 3D .poly is TetGen's format, not Triangle's)");
  }
  if (tok.size() > 2) h.attributes = r.count(tok[2], kHeader, "#attributes");
  if (tok.size() > 3) {
    const std::size_t m = r.count(tok[3], kHeader, "#boundary markers");
    if (m > 1)
      r.fail(r.line(), "bad vertex header: #boundary markers must be 0 or 1, found " +
                           in_quotes(tok[3]));
    h.markers = m == 1;
  }
  return h;
}

std::string vertex_columns(const VertexHeader& h) {
  std::string s = "id, x, y";
  if (h.attributes > 0) s += ", " + plural(h.attributes, "attribute", "attributes");
  if (h.markers) s += ", boundary marker";
  return s;
}

/// Reads the h.count vertex lines that follow the header into p.
void read_vertices(Records& r, const VertexHeader& h, Numbering& num, bool keep_lines, Pslg& p) {
  const std::string announced = announces(h.line, h.count, "vertex", "vertices");
  const std::size_t columns = 3 + h.attributes + (h.markers ? 1 : 0);
  const std::size_t guess = std::min<std::size_t>(h.count, 1 << 20);
  p.vertices.reserve(guess);
  p.vertex_attributes.reserve(guess);
  p.vertex_markers.reserve(guess);
  p.vertex_line.reserve(guess);
  std::vector<string_view> tok;
  for (std::size_t k = 0; k < h.count; ++k) {
    const std::string name = num.record(r, tok, k, "vertex", announced);
    if (tok.size() != columns)
      r.fail(r.line(), name + ": expected " + std::to_string(columns) + " fields (" +
                           vertex_columns(h) + "), found " + std::to_string(tok.size()));
    const double x = r.real(tok[1], name + ": x coordinate");
    const double y = r.real(tok[2], name + ": y coordinate");
    std::vector<double> attrs(h.attributes);
    for (std::size_t a = 0; a < h.attributes; ++a)
      attrs[a] = r.real(tok[3 + a], name + ": attribute " + std::to_string(a + 1));
    const int marker = h.markers ? r.marker(tok[columns - 1], name + ": boundary marker") : 0;
    p.vertices.push_back({x, y});
    p.vertex_attributes.push_back(std::move(attrs));
    p.vertex_markers.push_back(marker);
    p.vertex_line.push_back(keep_lines ? r.line() : 0);
  }
}

/// Reads the vertices of BASE.node, for a .poly that announces 0 vertices.
void read_node_companion(const std::string& poly_path, Numbering& num, Pslg& p) {
  const std::string node_path = std::filesystem::path(poly_path).replace_extension(".node").string();
  Records r(node_path,
            detail::read_text_file(node_path, " (" + poly_path +
                                           " announces 0 vertices, so they are read from there)"));
  std::vector<string_view> tok;
  if (!r.next(tok)) throw InputError(node_path + ": the file is empty (no vertex header line)");
  const VertexHeader h = vertex_header(r, tok);
  read_vertices(r, h, num, /*keep_lines=*/false, p);
  if (r.next(tok))
    r.fail(r.line(), "unexpected content after the " + plural(h.count, "vertex", "vertices") +
                         " (" + announces(h.line, h.count, "vertex", "vertices") +
                         "; more vertices than announced?)");
}

// ---------------------------------------------------------------------------------------------
// Segments, holes, regions

/// The header of a section after the previous one: a line of at most `max_fields` fields. When
/// it has more, the previous section probably has more lines than its header announced.
void section_header(Records& r, const std::vector<string_view>& tok, std::size_t max_fields,
                    const std::string& form, const std::string& previous, const char* elements) {
  if (tok.size() > max_fields)
    r.fail(r.line(), "expected " + form + " after " + previous + ", found " +
                         std::to_string(tok.size()) + " fields (more " + elements +
                         " than announced?)");
}

void read_segments(Records& r, Numbering& num, const std::string& vertex_origin, Pslg& p) {
  std::vector<string_view> tok;
  const std::string previous =
      "the " + plural(p.vertices.size(), "vertex", "vertices");
  const std::string form = "the segment header '<#segments> <#boundary markers>'";
  r.expect(tok, form + " after " + previous);
  section_header(r, tok, 2, form, previous, "vertices");
  const std::size_t header_line = r.line();
  const std::size_t count = r.count(tok[0], "segment header", "#segments");
  bool markers = false;
  if (tok.size() > 1) {
    const std::size_t m = r.count(tok[1], "segment header", "#boundary markers");
    if (m > 1)
      r.fail(r.line(), "bad segment header: #boundary markers must be 0 or 1, found " +
                           in_quotes(tok[1]));
    markers = m == 1;
  }

  const std::string announced = announces(header_line, count, "segment", "segments");
  const std::size_t columns = markers ? 4 : 3;
  const std::size_t nv = p.vertices.size();
  const std::size_t guess = std::min<std::size_t>(count, 1 << 20);
  p.segments.reserve(guess);
  p.segment_markers.reserve(guess);
  p.segment_line.reserve(guess);
  for (std::size_t k = 0; k < count; ++k) {
    const std::string name = num.record(r, tok, k, "segment", announced);
    if (tok.size() != columns)
      r.fail(r.line(), name + ": expected " + std::to_string(columns) + " fields (id, vertex, " +
                           "vertex" + (markers ? ", boundary marker" : "") + "), found " +
                           std::to_string(tok.size()));
    std::array<std::uint32_t, 2> ends{};
    for (int e = 0; e < 2; ++e) {
      const string_view t = tok[1 + e];
      const auto v = parse_int(t);
      if (!v)
        r.fail(r.line(), name + ": " + (e == 0 ? "first" : "second") + " endpoint " + in_quotes(t) +
                             " is not an integer vertex number");
      const long long base = num.base.value_or(0);
      if (*v < base || *v - base >= static_cast<long long>(nv))
        r.fail(r.line(),
               name + " references vertex " + std::string(t) + ", which does not exist (" +
                   (nv == 0 ? std::string("there are no vertices")
                            : "vertices are numbered " + std::to_string(base) + ".." +
                                  std::to_string(base + static_cast<long long>(nv) - 1)) +
                   vertex_origin + ")");
      ends[e] = static_cast<std::uint32_t>(*v - base);
    }
    p.segments.push_back(ends);
    p.segment_markers.push_back(markers ? r.marker(tok[3], name + ": boundary marker") : 0);
    p.segment_line.push_back(r.line());
  }
}

void read_holes(Records& r, Numbering& num, Pslg& p) {
  std::vector<string_view> tok;
  const std::string previous = "the " + plural(p.segments.size(), "segment", "segments");
  const std::string form = "the number of holes";
  r.expect(tok, form + " after " + previous);
  section_header(r, tok, 1, form, previous, "segments");
  const std::size_t header_line = r.line();
  const std::size_t count = r.count(tok[0], "hole header", "#holes");
  const std::string announced = announces(header_line, count, "hole", "holes");
  for (std::size_t k = 0; k < count; ++k) {
    const std::string name = num.record(r, tok, k, "hole", announced);
    if (tok.size() != 3)
      r.fail(r.line(), name + ": expected 3 fields (id, x, y), found " +
                           std::to_string(tok.size()));
    p.holes.push_back({r.real(tok[1], name + ": x coordinate"),
                       r.real(tok[2], name + ": y coordinate")});
    p.hole_line.push_back(r.line());
  }
}

/// The optional regions section, then the end of the file.
void read_regions(Records& r, Numbering& num, Pslg& p) {
  std::vector<string_view> tok;
  const std::string previous = "the " + plural(p.holes.size(), "hole", "holes");
  if (!r.next(tok)) return;  // no regions section
  section_header(r, tok, 1, "the number of regional attributes and/or area constraints",
                 previous, "holes");
  const std::size_t header_line = r.line();
  const std::size_t count = r.count(tok[0], "region header", "#regions");
  const std::string announced = announces(header_line, count, "region", "regions");
  for (std::size_t k = 0; k < count; ++k) {
    const std::string name = num.record(r, tok, k, "region", announced);
    if (tok.size() < 3 || tok.size() > 5)
      r.fail(r.line(), name + ": expected 3 to 5 fields (id, x, y[, attribute[, maximum " +
                           "area]]), found " + std::to_string(tok.size()));
    Pslg::Region reg;
    reg.point = {r.real(tok[1], name + ": x coordinate"), r.real(tok[2], name + ": y coordinate")};
    if (tok.size() > 3) reg.attribute = r.real(tok[3], name + ": regional attribute");
    // As Triangle: a fourth value alone is both the attribute and the area constraint.
    if (tok.size() == 4) reg.max_area = reg.attribute;
    if (tok.size() > 4) reg.max_area = r.real(tok[4], name + ": maximum area");
    // Triangle constrains only with a positive area; Pslg marks "none" with a negative value.
    if (!(reg.max_area > 0)) reg.max_area = -1;
    p.regions.push_back(reg);
    p.region_line.push_back(r.line());
  }
  if (r.next(tok))
    r.fail(r.line(), "unexpected content after the " + plural(count, "region", "regions") + " (" +
                         announced + "; more regions than announced?)");
}

}  // namespace

Pslg read_poly(const std::string& path) {
  Records r(path, detail::read_text_file(path));
  if (r.blank())
    throw InputError(path + ": the file is empty (nothing but blanks and comments)");

  Pslg p;
  p.source = path;
  Numbering num;
  std::vector<string_view> tok;
  r.next(tok);
  const VertexHeader h = vertex_header(r, tok);
  std::string vertex_origin;
  if (h.count == 0) {
    read_node_companion(path, num, p);
    vertex_origin =
        " in " + std::filesystem::path(path).replace_extension(".node").string();
  } else {
    read_vertices(r, h, num, /*keep_lines=*/true, p);
  }
  read_segments(r, num, vertex_origin, p);
  read_holes(r, num, p);
  read_regions(r, num, p);
  p.first_index = static_cast<int>(num.base.value_or(0));
  return p;
}

}  // namespace treemesh::io
