// OFF surfaces (surface_reader.h has the format).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io::detail {

using std::string_view;

namespace {

/// Parses the OFF header keyword ([ST][C][N][4][n]OFF); false when `tok` is not one.
bool off_keyword(string_view tok, bool& four, bool& ndim) {
  if (tok.substr(0, 2) == "ST") tok.remove_prefix(2);
  if (tok.substr(0, 1) == "C") tok.remove_prefix(1);
  if (tok.substr(0, 1) == "N") tok.remove_prefix(1);
  four = tok.substr(0, 1) == "4";
  if (four) tok.remove_prefix(1);
  ndim = tok.substr(0, 1) == "n";
  if (ndim) tok.remove_prefix(1);
  return tok == "OFF";
}

}  // namespace

Parsed read_off(const Source& src) {
  if (src.blank_or_comments())
    throw InputError(src.file() + ": the file is empty (nothing but blanks and comments)");
  Parsed out;
  LineCursor cur(src.text());
  std::vector<string_view> tok;
  cur.next_fields(tok);
  std::size_t first = 0;  // where the counts start in tok
  if (!parse_int(tok[0])) {
    bool four = false, ndim = false;
    if (!off_keyword(tok[0], four, ndim))
      src.fail(cur.line(),
               "expected the OFF header keyword ('OFF', 'COFF', 'NOFF', ...) or "
               "the vertex and face counts, found " +
                   in_quotes(tok[0]));
    if (tok.size() > 1 && lower(tok[1]) == "binary")
      src.fail(cur.line(), "binary OFF is not supported (only ascii OFF)");
    if (four || ndim)
      src.fail(cur.line(), "the OFF variant " + in_quotes(tok[0]) +
                               " (homogeneous or n-dimensional coordinates) is not supported");
    first = 1;
    if (tok.size() == 1) {  // the counts are on the next line
      if (!cur.next_fields(tok))
        src.fail(cur.line(),
                 "unexpected end of file: expected the counts "
                 "'<#vertices> <#faces> <#edges>' after the OFF keyword");
      first = 0;
    }
  }
  const std::size_t header_line = cur.line();
  const std::size_t nfields = tok.size() - first;
  if (nfields < 2 || nfields > 3)
    src.fail(header_line, "expected the counts '<#vertices> <#faces> [<#edges>]', found " +
                              plural(nfields, "field", "fields"));
  const std::size_t nv = src.count(tok[first], header_line, "the number of vertices");
  const std::size_t nf = src.count(tok[first + 1], header_line, "the number of faces");
  if (nfields == 3) src.count(tok[first + 2], header_line, "the number of edges");
  if (nv > kMaxVertices)
    src.fail(header_line, "too many vertices (" + num(nv) + "; at most " + num(kMaxVertices) + ")");
  const std::string announced = "the header at line " + num(header_line) + " announces " +
                                plural(nv, "vertex", "vertices") + " and " +
                                plural(nf, "face", "faces");

  out.vertices.reserve(src.guess(nv, 6));
  for (std::size_t i = 0; i < nv; ++i) {
    if (!cur.next_fields(tok))
      src.fail(cur.line(), "unexpected end of file: expected vertex " + num(i) + " (" + announced +
                               ", " + num(i) + " read)");
    const std::string name = "vertex " + num(i);
    if (tok.size() < 3)
      src.fail(cur.line(), name + ": expected at least 3 fields (x y z), found " + num(tok.size()));
    Vec<3> x;
    for (int a = 0; a < 3; ++a)
      x[a] = src.coordinate(tok[a], cur.line(), name + ": " + kAxis[a] + " coordinate");
    out.vertices.push_back(x);
  }

  out.faces.corners.reserve(src.guess(3 * nf, 2));
  out.faces.begin.reserve(src.guess(nf, 6) + 1);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!cur.next_fields(tok))
      src.fail(cur.line(), "unexpected end of file: expected face " + num(f) + " (" + announced +
                               ", " + plural(f, "face", "faces") + " read)");
    const std::string name = "face " + num(f);
    const auto n = parse_int(tok[0]);
    if (!n || *n < 0)
      src.fail(cur.line(), name + ": the number of corners " + in_quotes(tok[0]) +
                               " is not a non-negative integer");
    if (*n < 3)
      src.fail(cur.line(), name + " has " +
                               plural(static_cast<std::size_t>(*n), "corner", "corners") +
                               "; a face needs at least 3");
    const auto corners = static_cast<std::size_t>(*n);
    if (tok.size() - 1 < corners)
      src.fail(cur.line(), name + ": expected " + num(corners) +
                               " vertex indices after the corner count, found " +
                               num(tok.size() - 1));
    for (std::size_t k = 1; k <= corners; ++k) {  // anything after the indices is a colour
      const auto v = parse_int(tok[k]);
      if (!v)
        src.fail(cur.line(), name + ": vertex index " + in_quotes(tok[k]) + " is not an integer");
      if (*v < 0 || static_cast<unsigned long long>(*v) >= nv)
        src.fail(cur.line(), name + " references vertex " + std::string(tok[k]) +
                                 ", which does not exist (" + numbering(nv, 0) + ")");
      out.faces.corners.push_back(static_cast<std::uint32_t>(*v));
    }
    out.faces.close();
  }
  if (cur.next_fields(tok))
    src.fail(cur.line(), "unexpected content after the " + plural(nf, "face", "faces") + " (" +
                             announced + "; more faces than announced?)");
  if (nf == 0)
    throw InputError(src.file() + ": no triangles: the file has " +
                     plural(nv, "vertex", "vertices") + " and no faces");
  return out;
}

}  // namespace treemesh::io::detail
