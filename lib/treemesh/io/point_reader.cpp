// Point-set readers for .xyz/.txt, .csv, .node (Triangle/TetGen) and .ply (ascii and binary).
// The whole file is read into memory and parsed with std::string_view and std::from_chars;
// every defect is reported as a typed exception naming the file and line (error.h).

#include "treemesh/io/point_reader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/io/ply_header.h"
#include "treemesh/io/ply_scalar.h"
#include "treemesh/io/text_tokens.h"

namespace treemesh::io {

namespace {

using std::string_view;

using detail::in_quotes;
using detail::is_blank;
using detail::LineCursor;
using detail::parse_double;
using detail::parse_int;
using detail::split_ws;
using detail::strip_comment;
using detail::trim;

// ---------------------------------------------------------------------------------------------
// Small text helpers (the shared ones are in text_tokens.h)

std::string lower(string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

// ---------------------------------------------------------------------------------------------
// Shared reading state

struct Reader {
  std::string file;  // the path as given, for messages
  std::string text;  // the whole file

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw ParseError(file, line, what);
  }

  /// A coordinate token: must be a finite number.
  double coordinate(string_view tok, std::size_t line, std::size_t column) const {
    const auto v = parse_double(tok);
    if (!v)
      fail(line, "column " + std::to_string(column) + ": " + in_quotes(tok) + " is not a number");
    if (!std::isfinite(*v))
      fail(line, "column " + std::to_string(column) + ": non-finite coordinate " + in_quotes(tok));
    return *v;
  }

  void no_points() const { throw InputError(file + ": no points in the file"); }
};

void push_point(PointSet& ps, double x, double y, double z, std::size_t line) {
  ps.points.push_back({x, y, z});
  ps.lines.push_back(line);
}

// ---------------------------------------------------------------------------------------------
// .xyz / .txt: "x y [z] [ignored...]" per line

PointSet read_xyz(const Reader& r) {
  PointSet ps;
  LineCursor cur(r.text);
  std::vector<string_view> tok;
  std::size_t columns = 0, first_line = 0;
  while (cur.next_fields(tok)) {
    if (columns == 0) {
      if (tok.size() < 2)
        r.fail(cur.line(), "expected 2 or 3 columns (x y [z]), found " +
                               std::to_string(tok.size()) + " (" + in_quotes(tok[0]) + ")");
      columns = tok.size();
      first_line = cur.line();
      ps.dim = columns == 2 ? 2 : 3;
    } else if (tok.size() != columns) {
      r.fail(cur.line(), "inconsistent columns: found " + std::to_string(tok.size()) +
                             " columns but line " + std::to_string(first_line) + " has " +
                             std::to_string(columns));
    }
    const double x = r.coordinate(tok[0], cur.line(), 1);
    const double y = r.coordinate(tok[1], cur.line(), 2);
    const double z = ps.dim == 3 ? r.coordinate(tok[2], cur.line(), 3) : 0.0;
    push_point(ps, x, y, z, cur.line());
  }
  if (ps.points.empty()) r.no_points();
  return ps;
}

// ---------------------------------------------------------------------------------------------
// .csv: ',' or ';' separated, optional header naming x, y[, z]

void split_sep(string_view s, char sep, std::vector<string_view>& out) {
  out.clear();
  std::size_t b = 0;
  while (true) {
    const auto e = s.find(sep, b);
    out.push_back(trim(s.substr(b, e == string_view::npos ? string_view::npos : e - b)));
    if (e == string_view::npos) break;
    b = e + 1;
  }
}

string_view unquote(string_view s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    s = trim(s.substr(1, s.size() - 2));
  return s;
}

PointSet read_csv(const Reader& r) {
  PointSet ps;
  LineCursor cur(r.text);
  std::vector<string_view> f;
  string_view line;
  char sep = 0;
  std::size_t fields = 0, first_line = 0;
  bool header = false;
  std::size_t col[3] = {0, 1, 2};  // field index of x, y, z
  while (cur.next(line)) {
    line = trim(strip_comment(line));
    if (line.empty()) continue;
    if (sep == 0) {  // the first non-comment line decides the separator and the header
      sep = line.find(';') != string_view::npos ? ';' : ',';
      split_sep(line, sep, f);
      if (f.size() < 2)
        r.fail(cur.line(),
               "expected 2 or 3 fields separated by ',' or ';', found 1 (" + in_quotes(line) + ")");
      fields = f.size();
      first_line = cur.line();
      header = !std::all_of(f.begin(), f.end(),
                            [](string_view s) { return parse_double(s).has_value(); });
      if (header) {
        std::optional<std::size_t> found[3];
        for (std::size_t i = 0; i < f.size(); ++i) {
          const std::string name = lower(unquote(f[i]));
          if (name.size() != 1 || name[0] < 'x' || name[0] > 'z') continue;
          auto& slot = found[name[0] - 'x'];
          if (slot) r.fail(cur.line(), "header names column " + in_quotes(name) + " twice");
          slot = i;
        }
        if (!found[0] || !found[1])
          r.fail(cur.line(), "header " + in_quotes(line) + " does not name x and y columns");
        col[0] = *found[0];
        col[1] = *found[1];
        ps.dim = found[2] ? 3 : 2;
        if (found[2]) col[2] = *found[2];
        continue;
      }
      if (fields > 3)
        r.fail(cur.line(), "expected 2 or 3 columns (x,y[,z]) without a header, found " +
                               std::to_string(fields));
      ps.dim = static_cast<int>(fields);
    } else {
      split_sep(line, sep, f);
      if (f.size() != fields)
        r.fail(cur.line(), "inconsistent columns: found " + std::to_string(f.size()) +
                               " fields but " + (header ? "the header" : "the first line") +
                               " (line " + std::to_string(first_line) + ") has " +
                               std::to_string(fields));
    }
    double c[3] = {0, 0, 0};
    for (int a = 0; a < ps.dim; ++a) c[a] = r.coordinate(f[col[a]], cur.line(), col[a] + 1);
    push_point(ps, c[0], c[1], c[2], cur.line());
  }
  if (ps.points.empty()) r.no_points();
  return ps;
}

// ---------------------------------------------------------------------------------------------
// .node: "<#points> <dim> <#attr> <#markers>" then "id x y [z] attrs... [marker]"

PointSet read_node(const Reader& r) {
  PointSet ps;
  LineCursor cur(r.text);
  std::vector<string_view> tok;

  // Header: #points and dim are required, #attributes and #markers default to 0.
  if (!cur.next_fields(tok))
    throw InputError(r.file + ": no points in the file (no .node header line)");
  const std::size_t header_line = cur.line();
  if (tok.size() < 2 || tok.size() > 4)
    r.fail(header_line,
           "bad .node header: expected '<#points> <dim> <#attributes> <#markers>', "
           "found " +
               std::to_string(tok.size()) + " fields");
  long long h[4] = {0, 0, 0, 0};
  static const char* const names[4] = {"#points", "dimension", "#attributes", "#markers"};
  for (std::size_t i = 0; i < tok.size(); ++i) {
    const auto v = parse_int(tok[i]);
    if (!v || *v < 0)
      r.fail(header_line, "bad .node header: " + std::string(names[i]) + " " + in_quotes(tok[i]) +
                              " is not a non-negative integer");
    h[i] = *v;
  }
  if (h[1] != 2 && h[1] != 3)
    r.fail(header_line,
           "bad .node header: dimension must be 2 or 3, found " + std::to_string(h[1]));
  if (h[3] > 1)
    r.fail(header_line, "bad .node header: #markers must be 0 or 1, found " + std::to_string(h[3]));
  if (h[0] == 0)
    throw InputError(r.file + ": no points in the file (the .node header announces 0)");

  const auto count = static_cast<std::size_t>(h[0]);
  ps.dim = static_cast<int>(h[1]);
  const std::size_t columns = 1 + static_cast<std::size_t>(h[1] + h[2] + h[3]);
  ps.points.reserve(std::min(count, r.text.size() / 4));
  ps.lines.reserve(ps.points.capacity());
  long long first_id = 0;
  while (cur.next_fields(tok)) {
    if (ps.points.size() == count)
      r.fail(cur.line(), "more points than the " + std::to_string(count) +
                             " announced by the header (line " + std::to_string(header_line) + ")");
    if (tok.size() != columns)
      r.fail(cur.line(), "expected " + std::to_string(columns) + " columns (id, " +
                             std::to_string(h[1]) + " coordinates, " + std::to_string(h[2]) +
                             " attributes, " + std::to_string(h[3]) + " markers), found " +
                             std::to_string(tok.size()));
    const auto id = parse_int(tok[0]);
    if (!id) r.fail(cur.line(), "column 1: point id " + in_quotes(tok[0]) + " is not an integer");
    if (ps.points.empty()) {
      if (*id != 0 && *id != 1)
        r.fail(cur.line(), "the first point id must be 0 or 1, found " + in_quotes(tok[0]));
      first_id = *id;
    } else if (*id != first_id + static_cast<long long>(ps.points.size())) {
      r.fail(cur.line(), "point id " + in_quotes(tok[0]) + " is out of sequence (expected " +
                             std::to_string(first_id + static_cast<long long>(ps.points.size())) +
                             ")");
    }
    double c[3] = {0, 0, 0};
    for (int a = 0; a < ps.dim; ++a) c[a] = r.coordinate(tok[1 + a], cur.line(), 2 + a);
    for (std::size_t i = 1 + ps.dim; i < columns; ++i)
      if (!parse_double(tok[i]))
        r.fail(cur.line(),
               "column " + std::to_string(i + 1) + ": " + in_quotes(tok[i]) + " is not a number");
    push_point(ps, c[0], c[1], c[2], cur.line());
  }
  if (ps.points.size() < count)
    r.fail(cur.line(), "fewer points than the header announces: found " +
                           std::to_string(ps.points.size()) + " of " + std::to_string(count) +
                           " at the end of the file");
  return ps;
}

// ---------------------------------------------------------------------------------------------
// .ply

using detail::ply_integral;
using detail::ply_load;
using detail::ply_size;
using detail::ply_type;
using detail::PlyType;

using detail::PlyElement;
using detail::PlyFormat;
using detail::PlyProperty;
using detail::PlyRole;

/// The shared header (ply_header.h), then ours: one vertex element with scalar x and y (and
/// optionally z) properties, which become its coordinates.
struct PlyHeader : detail::PlyHeader {
  std::size_t vertex = 0;  // index of the vertex element
};

PlyHeader read_ply_header(const Reader& r) {
  PlyHeader h;
  static_cast<detail::PlyHeader&>(h) = detail::parse_ply_header(
      r.text, [&](std::size_t line, const std::string& m) { r.fail(line, m); });
  std::optional<std::size_t> vertex;
  for (std::size_t k = 0; k < h.elements.size(); ++k) {
    if (h.elements[k].name != "vertex") continue;
    if (vertex) r.fail(h.elements[k].line, "bad PLY header: a second vertex element");
    vertex = k;
  }
  if (!vertex) r.fail(h.body_line, "bad PLY header: no vertex element");
  h.vertex = *vertex;
  PlyElement& v = h.elements[h.vertex];
  bool has[3] = {false, false, false};
  for (auto& p : v.props) {
    if (p.name.size() != 1 || p.name[0] < 'x' || p.name[0] > 'z') continue;
    if (p.list)
      r.fail(p.line, "bad PLY header: vertex property " + in_quotes(p.name) +
                         " is a list, expected a scalar");
    p.role = PlyRole::Coord;
    p.axis = p.name[0] - 'x';
    has[p.axis] = true;
  }
  if (!has[0] || !has[1])
    r.fail(v.line, "bad PLY header: the vertex element has no x and y properties");
  return h;
}

int ply_dim(const PlyElement& v) {
  for (const auto& p : v.props)
    if (p.axis == 2) return 3;
  return 2;
}

std::string of_count(std::size_t i, std::size_t n) {
  return std::to_string(i) + " of " + std::to_string(n);
}

PointSet read_ply_ascii(const Reader& r, const PlyHeader& h) {
  PointSet ps;
  const PlyElement& v = h.elements[h.vertex];
  ps.dim = ply_dim(v);
  LineCursor cur(r.text, h.body_offset, h.body_line);
  string_view line;
  std::vector<string_view> tok;
  // One element instance per line: elements before the vertices are skipped line by line.
  for (std::size_t e = 0; e < h.vertex; ++e)
    for (std::size_t i = 0; i < h.elements[e].count; ++i) {
      do {
        if (!cur.next(line))
          r.fail(cur.line(), "fewer points than the header announces: the file ends in element " +
                                 in_quotes(h.elements[e].name) + " (" +
                                 of_count(i, h.elements[e].count) + ") before the vertices");
      } while (trim(line).empty());
    }
  ps.points.reserve(std::min(v.count, r.text.size() / 4));
  ps.lines.reserve(ps.points.capacity());
  for (std::size_t i = 0; i < v.count; ++i) {
    do {
      if (!cur.next(line))
        r.fail(cur.line(), "fewer points than the header announces: found " + of_count(i, v.count) +
                               " vertices at the end of the file");
      split_ws(line, tok);
    } while (tok.empty());
    const std::string where = "vertex " + std::to_string(i) + ": ";
    double c[3] = {0, 0, 0};
    std::size_t t = 0;
    for (const auto& p : v.props) {
      if (t >= tok.size())
        r.fail(cur.line(), where + "too few values for the properties in the header (found " +
                               std::to_string(tok.size()) + ")");
      if (p.list) {
        const auto n = parse_int(tok[t]);
        if (!n || *n < 0)
          r.fail(cur.line(), where + "list length " + in_quotes(tok[t]) + " of property " +
                                 in_quotes(p.name) + " is not a non-negative integer");
        t += 1 + static_cast<std::size_t>(*n);
        continue;
      }
      if (p.axis >= 0)
        c[p.axis] = r.coordinate(tok[t], cur.line(), t + 1);
      else if (!parse_double(tok[t]))
        r.fail(cur.line(),
               "column " + std::to_string(t + 1) + ": " + in_quotes(tok[t]) + " is not a number");
      ++t;
    }
    if (t != tok.size())
      r.fail(cur.line(), where + (t > tok.size() ? "too few" : "too many") +
                             " values for the properties in the header (expected " +
                             std::to_string(t) + ", found " + std::to_string(tok.size()) + ")");
    push_point(ps, c[0], c[1], c[2], cur.line());
  }
  return ps;
}

PointSet read_ply_binary(const Reader& r, const PlyHeader& h) {
  PointSet ps;
  const PlyElement& v = h.elements[h.vertex];
  ps.dim = ply_dim(v);
  const bool little = h.format == PlyFormat::BinaryLE;
  const auto* const data = reinterpret_cast<const unsigned char*>(r.text.data());
  const std::size_t end = r.text.size();
  std::size_t pos = h.body_offset;

  // Advances over one instance of element e, storing vertex coordinates in c; false when the
  // data ends inside it.
  const auto instance = [&](const PlyElement& e, double* c) {
    for (const auto& p : e.props) {
      if (p.list) {
        const std::size_t cs = ply_size(p.count_type);
        if (end - pos < cs) return false;
        const double n = ply_load(data + pos, p.count_type, !little);
        pos += cs;
        if (n < 0)
          r.fail(0, "element " + in_quotes(e.name) + ": negative list length in property " +
                        in_quotes(p.name));
        const std::size_t bytes = static_cast<std::size_t>(n) * ply_size(p.type);
        if (end - pos < bytes) return false;
        pos += bytes;
      } else {
        const std::size_t s = ply_size(p.type);
        if (end - pos < s) return false;
        if (p.axis >= 0) c[p.axis] = ply_load(data + pos, p.type, !little);
        pos += s;
      }
    }
    return true;
  };

  for (std::size_t e = 0; e < h.vertex; ++e) {
    const PlyElement& el = h.elements[e];
    const bool fixed =
        std::none_of(el.props.begin(), el.props.end(), [](const auto& p) { return p.list; });
    if (fixed) {  // skip the whole element at once
      std::size_t stride = 0;
      for (const auto& p : el.props) stride += ply_size(p.type);
      if (stride != 0 && (end - pos) / stride < el.count)
        r.fail(0, "truncated binary data in element " + in_quotes(el.name) + " (" +
                      std::to_string(el.count) + " items) before the vertices");
      pos += stride * el.count;
      continue;
    }
    double unused[3];
    for (std::size_t i = 0; i < el.count; ++i)
      if (!instance(el, unused))
        r.fail(0, "truncated binary data in element " + in_quotes(el.name) + " (item " +
                      of_count(i, el.count) + ") before the vertices");
  }

  std::size_t min_size = 0;
  for (const auto& p : v.props) min_size += p.list ? ply_size(p.count_type) : ply_size(p.type);
  ps.points.reserve(std::min(v.count, (end - pos) / std::max<std::size_t>(min_size, 1)));
  ps.lines.reserve(ps.points.capacity());
  for (std::size_t i = 0; i < v.count; ++i) {
    double c[3] = {0, 0, 0};
    if (!instance(v, c))
      r.fail(0, "truncated binary data: vertex " + of_count(i, v.count) +
                    " is incomplete (fewer points than the header announces)");
    for (int a = 0; a < ps.dim; ++a)
      if (!std::isfinite(c[a]))
        r.fail(0, "vertex " + std::to_string(i) + ": non-finite coordinate " +
                      std::string(1, static_cast<char>('x' + a)) + " = " + std::to_string(c[a]));
    push_point(ps, c[0], c[1], c[2], 0);
  }
  return ps;
}

PointSet read_ply(const Reader& r) {
  const PlyHeader h = read_ply_header(r);
  if (h.elements[h.vertex].count == 0)
    throw InputError(r.file + ": no points in the file (the PLY vertex element is empty)");
  return h.format == PlyFormat::Ascii ? read_ply_ascii(r, h) : read_ply_binary(r, h);
}

}  // namespace

PointSet read_points(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  PointSet (*parse)(const Reader&) = nullptr;
  if (ext == ".xyz" || ext == ".txt")
    parse = &read_xyz;
  else if (ext == ".csv")
    parse = &read_csv;
  else if (ext == ".node")
    parse = &read_node;
  else if (ext == ".ply")
    parse = &read_ply;
  else
    throw ParameterError("cannot read points from " + path + ": unknown extension " +
                         (ext.empty() ? std::string("(none)") : in_quotes(ext)) +
                         " (expected .xyz, .txt, .csv, .node or .ply)");

  Reader r{path, detail::read_text_file(path)};
  if (std::all_of(r.text.begin(), r.text.end(), [](char c) { return is_blank(c) || c == '\n'; }))
    throw InputError(path + ": the file is empty");
  return parse(r);
}

}  // namespace treemesh::io
