// TetGen piecewise linear complexes as surfaces: .smesh and 3D .poly (surface_reader.h has what
// is read and what is refused).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io::detail {

using std::string_view;

namespace {

/// The next non-blank, non-comment line's fields into tok. @throws ParseError at the end,
/// naming `what` was expected.
void expect_fields(const Source& src, LineCursor& cur, std::vector<string_view>& tok,
                   const std::string& what) {
  if (!cur.next_fields(tok)) src.fail(cur.line(), "unexpected end of file: expected " + what);
}

/// An integer field of a TetGen file.
long long integer(const Source& src, std::size_t line, string_view tok, const std::string& what) {
  const auto v = parse_int(tok);
  if (!v) src.fail(line, what + " " + in_quotes(tok) + " is not an integer");
  return *v;
}

/// The node lines of part 1 (or of BASE.node): "<index> <x> <y> <z> [attributes] [marker]".
long long read_node_lines(const Source& src, LineCursor& cur, std::vector<string_view>& tok,
                          std::size_t n, std::size_t header_line, Parsed& out) {
  out.vertices.reserve(src.guess(n, 8));
  long long base = 0;
  for (std::size_t i = 0; i < n; ++i) {
    expect_fields(src, cur, tok,
                  "node " + num(i) + " (the header at line " + num(header_line) + " announces " +
                      plural(n, "node", "nodes") + ")");
    if (tok.size() < 4)
      src.fail(cur.line(), "node " + num(i) + ": expected '<index> <x> <y> <z>', found " +
                               plural(tok.size(), "field", "fields"));
    const long long index = integer(src, cur.line(), tok[0], "the node index");
    if (i == 0) {
      if (index != 0 && index != 1)
        src.fail(cur.line(), "the first node has index " + std::to_string(index) +
                                 "; TetGen numbers nodes from 0 or 1");
      base = index;
    } else if (index != base + static_cast<long long>(i)) {
      src.fail(cur.line(), "node index " + std::to_string(index) +
                               " is out of sequence (expected " +
                               std::to_string(base + static_cast<long long>(i)) + ")");
    }
    Vec<3> x;
    for (int a = 0; a < 3; ++a)
      x[a] = src.coordinate(tok[1 + a], cur.line(),
                            "node " + std::to_string(index) + ": " + kAxis[a] + " coordinate");
    out.vertices.push_back(x);
  }
  return base;
}

/// Part 1, the node list: "<#points> <dim> <#attributes> <markers>" then one node a line.
/// Appends the nodes to out.vertices; returns the numbering base (0 or 1, that of the first
/// node). With 0 points the nodes come from BASE.node (then `nodes_file` is set to it).
long long read_nodes(const Source& src, LineCursor& cur, std::vector<string_view>& tok, Parsed& out,
                     std::string* nodes_file) {
  expect_fields(src, cur, tok, "the node header '<#points> <dim> <#attributes> <markers>'");
  const std::size_t line = cur.line();
  const std::size_t n = src.count(tok[0], line, "the number of nodes");
  if (tok.size() > 1 && integer(src, line, tok[1], "the dimension") != 3)
    src.fail(line, "the dimension is " + std::string(tok[1]) + "; a surface needs 3");
  if (n > kMaxVertices) src.fail(line, "too many nodes (at most " + num(kMaxVertices) + ")");
  if (n > 0) return read_node_lines(src, cur, tok, n, line, out);
  // 0 nodes: TetGen reads them from BASE.node.
  const std::filesystem::path p(src.file());
  *nodes_file = (p.parent_path() / p.stem()).string() + ".node";
  const Source nodes(*nodes_file, read_text_file(*nodes_file, " (the node list of " + src.file() +
                                                                  " says 0 nodes)"));
  LineCursor ncur(nodes.text());
  expect_fields(nodes, ncur, tok, "the node header '<#points> <dim> <#attributes> <markers>'");
  const std::size_t nn = nodes.count(tok[0], ncur.line(), "the number of nodes");
  if (nn == 0) nodes.fail(ncur.line(), "the node file has no nodes");
  if (nn > kMaxVertices) nodes.fail(ncur.line(), "too many nodes");
  return read_node_lines(nodes, ncur, tok, nn, ncur.line(), out);
}

/// One polygon "<#corners> c1 ... ck [rest]" at tok[from..]; returns the index after it.
/// Polygons of one or two corners (points and segments inside a facet) add nothing.
std::size_t read_polygon(const Source& src, std::size_t line, const std::vector<string_view>& tok,
                         std::size_t from, long long base, const std::string& name, Parsed& out) {
  const long long k = integer(src, line, tok[from], name + ": the number of corners");
  if (k < 1) src.fail(line, name + " has " + std::to_string(k) + " corners");
  if (tok.size() < from + 1 + static_cast<std::size_t>(k))
    src.fail(line, name + " announces " + std::to_string(k) + " corners but the line has " +
                       num(tok.size() - from - 1));
  const auto nv = static_cast<long long>(out.vertices.size());
  for (long long c = 0; c < k; ++c) {
    const long long v =
        integer(src, line, tok[from + 1 + static_cast<std::size_t>(c)], name + ": corner");
    if (v < base || v - base >= nv)
      src.fail(line, name + " references node " + std::to_string(v) + ", which does not exist (" +
                         numbering(out.vertices.size(), base) + ")");
    if (k >= 3) out.faces.corners.push_back(static_cast<std::uint32_t>(v - base));
  }
  if (k >= 3) out.faces.close();
  return from + 1 + static_cast<std::size_t>(k);
}

/// Part 2, the facets: .smesh one polygon a line "<#corners> c1 .. ck [marker]"; .poly
/// "<#polygons> [#holes] [marker]" followed by its polygon lines (and hole lines).
void read_facets(const Source& src, LineCursor& cur, std::vector<string_view>& tok, long long base,
                 bool poly, Parsed& out) {
  expect_fields(src, cur, tok, "the facet header '<#facets> <markers>'");
  const std::size_t line = cur.line();
  const std::size_t nf = src.count(tok[0], line, "the number of facets");
  const bool markers = tok.size() > 1 && integer(src, line, tok[1], "the marker flag") != 0;
  out.tagged = markers;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::string name = "facet " + num(f + 1);  // the first is facet 1
    expect_fields(src, cur, tok,
                  name + " (" + plural(nf, "facet is", "facets are") + " announced)");
    const std::size_t fline = cur.line();
    int marker = 0;
    if (!poly) {
      const std::size_t next = read_polygon(src, fline, tok, 0, base, name, out);
      if (markers && next < tok.size())
        marker = static_cast<int>(integer(src, fline, tok[next], name + ": the marker"));
    } else {
      const long long np = integer(src, fline, tok[0], name + ": the number of polygons");
      const long long nh =
          tok.size() > 1 ? integer(src, fline, tok[1], name + ": the number of holes") : 0;
      if (np < 1 || nh < 0) src.fail(fline, name + ": bad polygon or hole count");
      if (nh > 0)
        src.fail(fline, name + " has " + plural(static_cast<std::size_t>(nh), "hole", "holes") +
                            "; facet holes are not supported (split the facet)");
      if (markers && tok.size() > 2)
        marker = static_cast<int>(integer(src, fline, tok[2], name + ": the marker"));
      for (long long p = 0; p < np; ++p) {
        expect_fields(src, cur, tok, name + ": polygon " + std::to_string(p));
        read_polygon(src, cur.line(), tok, 0, base, name + ", polygon " + std::to_string(p), out);
      }
    }
    if (markers) out.faces.tag.resize(out.faces.size(), marker);
  }
}

}  // namespace

Parsed read_tetgen_plc(const Source& src, bool poly) {
  if (src.blank_or_comments())
    throw InputError(src.file() + ": the file is empty (nothing but blanks and comments)");
  Parsed out;
  out.orient = true;  // TetGen's facets carry no orientation
  LineCursor cur(src.text());
  std::vector<string_view> tok;
  std::string nodes_file;
  const long long base = read_nodes(src, cur, tok, out, &nodes_file);
  read_facets(src, cur, tok, base, poly, out);
  // Parts 3 and 4 (volume holes, regions) are not surface geometry: the mesher's inside test
  // and its regions come from the surface itself.
  if (out.faces.size() == 0)
    throw InputError(src.file() + ": no facets with three or more corners: nothing to mesh");
  return out;
}

}  // namespace treemesh::io::detail
