// Triangle-surface readers for OFF, OBJ, STL (ascii and binary) and PLY (ascii and binary of
// either byte order), see surface_reader.h. The whole file is read into memory and parsed with
// std::string_view and std::from_chars (text_tokens.h), so that every defect is reported with
// file, line and element.
//
// Why not CGAL's readers (CGAL::IO::read_polygon_soup and the per-format read_OFF, read_OBJ,
// read_STL, read_PLY of CGAL 5.5): they return false without saying where or why, the
// file-name overloads print to std::cerr by default (verbose = true), they keep neither OBJ
// groups, STL solid names nor PLY face properties, the PLY reader skips tristrips, and the STL
// welding keys a std::map by the points, which NaN coordinates would break. Their OFF reader
// would have covered the variants rejected here (binary OFF, 4OFF, nOFF), but it reserves
// whatever the header announces (a lying header is a std::bad_alloc, not an error message),
// accepts faces of 0 corners, and reads Geomview's binary faces without their colour count.
// CGAL does the geometry: the exact 2D orientation predicate of the polygon triangulation.
// (The tests read the corpus with CGAL's readers as an independent check of these ones.)

#include "treemesh/io/surface_reader.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/io/ply_header.h"
#include "treemesh/io/ply_scalar.h"
#include "treemesh/io/text_tokens.h"
#include "treemesh/mesh/surface_check.h"

namespace treemesh::io {

namespace {

using mesh::TriangleSurface;
using std::string_view;
using Triangle = std::array<std::uint32_t, 3>;

using detail::in_quotes;
using detail::is_blank;
using detail::LineCursor;
using detail::parse_double;
using detail::parse_int;
using detail::split_ws;
using detail::strip_comment;
using detail::trim;

constexpr std::size_t kMaxVertices = UINT32_MAX;  // vertex indices are std::uint32_t

// ---------------------------------------------------------------------------------------------
// Small helpers

std::string lower(string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::string fmt(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string num(std::size_t i) { return std::to_string(i); }

std::string plural(std::size_t n, const char* one, const char* many) {
  return num(n) + " " + (n == 1 ? one : many);
}

/// The fields from `from` on, joined by single blanks (group and solid names).
std::string join(const std::vector<string_view>& tok, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < tok.size(); ++i) {
    if (i > from) s += ' ';
    s += tok[i];
  }
  return s;
}

const char* const kAxis[3] = {"x", "y", "z"};

/// "vertices are numbered 0..7" / "there are no vertices", for index errors.
std::string numbering(std::size_t nv, long long base) {
  if (nv == 0) return "the file has no vertices";
  return "vertices are numbered " + std::to_string(base) + ".." +
         std::to_string(static_cast<long long>(nv) - 1 + base);
}

// ---------------------------------------------------------------------------------------------
// What a parser produces: vertices and faces (polygons) before triangulation

struct Faces {
  std::vector<std::uint32_t> corners;  // all faces' vertex indices, concatenated
  std::vector<std::size_t> begin{0};   // face f is corners[begin[f], begin[f + 1])
  std::vector<int> tag;                // per face, when the file has groups

  std::size_t size() const { return begin.size() - 1; }
  void close() { begin.push_back(corners.size()); }
};

struct Parsed {
  std::vector<Vec<3>> vertices;
  Faces faces;
  bool tagged = false;
  std::vector<std::string> tag_names;
};

class Source {
 public:
  Source(std::string file, std::string text) : file_(std::move(file)), text_(std::move(text)) {}
  Source(const Source&) = delete;  // cursors point into text_
  Source& operator=(const Source&) = delete;

  const std::string& file() const { return file_; }
  const std::string& text() const { return text_; }

  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw ParseError(file_, line, what);
  }

  /// A coordinate field: a finite number. `what` names it ("vertex 3: y coordinate").
  double coordinate(string_view tok, std::size_t line, const std::string& what) const {
    const auto v = parse_double(tok);
    if (!v) fail(line, what + " " + in_quotes(tok) + " is not a number");
    if (!std::isfinite(*v)) fail(line, what + " " + in_quotes(tok) + " is not finite");
    return *v;
  }

  /// A count in a header: a non-negative integer.
  std::size_t count(string_view tok, std::size_t line, const std::string& what) const {
    const auto v = parse_int(tok);
    if (!v || *v < 0) fail(line, what + " " + in_quotes(tok) + " is not a non-negative integer");
    return static_cast<std::size_t>(*v);
  }

  /// True when the text is nothing but blanks and '#' comments.
  bool blank_or_comments() const {
    LineCursor cur(text_);
    std::vector<string_view> tok;
    return !cur.next_fields(tok);
  }

  /// At most `n`, and at most what a file of this size can hold at `bytes` bytes per item:
  /// a reservation that a lying header cannot blow up.
  std::size_t guess(std::size_t n, std::size_t bytes) const {
    return std::min(n, text_.size() / std::max<std::size_t>(bytes, 1) + 1);
  }

 private:
  std::string file_;
  std::string text_;
};

// ---------------------------------------------------------------------------------------------
// Polygon triangulation (surface_reader.h: fan when convex, else ear clipping, exact predicates)

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;

/// The fan from order[0] over the corners c[order[k]].
void fan(const std::uint32_t* c, const std::vector<std::size_t>& order,
         std::vector<Triangle>& out) {
  for (std::size_t k = 1; k + 1 < order.size(); ++k)
    out.push_back({c[order[0]], c[order[k]], c[order[k + 1]]});
}

/// True when the polygon p, whose corners all turn the same way, winds once around: a total
/// turning of 2 pi, not a multiple of it as in a pentagram.
bool winds_once(const std::vector<Point2>& p) {
  const std::size_t n = p.size();
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = p[(i + n - 1) % n];
    const Point2& b = p[i];
    const Point2& c = p[(i + 1) % n];
    const double ux = b.x() - a.x(), uy = b.y() - a.y(), vx = c.x() - b.x(), vy = c.y() - b.y();
    total += std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  }
  return std::abs(std::abs(total) - 2 * std::numbers::pi) < std::numbers::pi;
}

/// Appends the triangles of the polygon with corners c[0..n) to `out`.
void triangulate(const std::vector<Vec<3>>& vertices, const std::uint32_t* c, std::size_t n,
                 std::vector<Triangle>& out) {
  if (n == 3) {
    out.push_back({c[0], c[1], c[2]});
    return;
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;

  // Newell normal: component `ax` is twice the signed area of the projection along ax.
  double normal[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<3>& a = vertices[c[i]];
    const Vec<3>& b = vertices[c[(i + 1) % n]];
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  int ax = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(normal[a]) > std::abs(normal[ax])) ax = a;
  if (!(std::abs(normal[ax]) > 0)) {  // no area in any projection: nothing better than a fan
    fan(c, order, out);
    return;
  }
  const int u = (ax + 1) % 3, w = (ax + 2) % 3;  // (u, w, ax) is right-handed
  std::vector<Point2> p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(vertices[c[i]][u], vertices[c[i]][w]);
  const CGAL::Orientation turn = normal[ax] > 0 ? CGAL::LEFT_TURN : CGAL::RIGHT_TURN;
  const CGAL::Orientation back = normal[ax] > 0 ? CGAL::RIGHT_TURN : CGAL::LEFT_TURN;

  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i)
    convex = CGAL::orientation(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) == turn;
  if (convex && winds_once(p)) {
    fan(c, order, out);
    return;
  }

  // Ear clipping on a circular list of the remaining corners: corner b is an ear when it turns
  // the polygon's way and no other remaining corner lies in the closed triangle (a, b, d) of it
  // and its neighbours. A cursor walks around the list, starting at the second corner, cutting
  // each ear it meets; a full turn without an ear means the projection crosses itself.
  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  const auto is_ear = [&](std::size_t a, std::size_t b, std::size_t d) {
    if (CGAL::orientation(p[a], p[b], p[d]) != turn) return false;
    for (std::size_t r = next[d]; r != a; r = next[r]) {
      if (c[r] == c[a] || c[r] == c[b] || c[r] == c[d]) continue;  // a corner used twice
      if (CGAL::orientation(p[a], p[b], p[r]) != back &&
          CGAL::orientation(p[b], p[d], p[r]) != back &&
          CGAL::orientation(p[d], p[a], p[r]) != back)
        return false;
    }
    return true;
  };
  std::size_t left = n, cur = 1, misses = 0;
  while (left > 3 && misses < left) {
    const std::size_t a = prev[cur], d = next[cur];
    if (is_ear(a, cur, d)) {
      out.push_back({c[a], c[cur], c[d]});
      next[a] = d;
      prev[d] = a;
      --left;
      misses = 0;
      cur = d;
    } else {
      ++misses;
      cur = d;
    }
  }
  order.clear();
  for (std::size_t k = 0, i = cur; k < left; ++k, i = next[i]) order.push_back(i);
  fan(c, order, out);  // the last triangle, or a fan when no ear was left
}

// ---------------------------------------------------------------------------------------------
// OFF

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

// ---------------------------------------------------------------------------------------------
// OBJ

Parsed read_obj(const Source& src) {
  if (src.blank_or_comments())
    throw InputError(src.file() + ": the file is empty (nothing but blanks and comments)");
  Parsed out;
  LineCursor cur(src.text());
  std::vector<string_view> tok;
  string_view raw;
  std::string joined;  // a statement continued over lines with '\'
  // Faces referencing a vertex that is not defined yet: checked at the end (line, index).
  std::vector<std::pair<std::size_t, long long>> forward;
  std::vector<std::string> names;  // tag -> group name
  std::unordered_map<std::string, int> tag_of;
  std::string group = "default";
  int tag = -1;  // the tag of `group`, once it has a face
  bool groups = false;
  std::size_t faces_seen = 0;

  while (cur.next(raw)) {
    const std::size_t line = cur.line();  // the statement's first line
    string_view text = raw;
    if (!text.empty() && text.back() == '\\') {
      joined.assign(text.substr(0, text.size() - 1));
      string_view more;
      bool continued = true;
      while (continued && cur.next(more)) {
        continued = !more.empty() && more.back() == '\\';
        if (continued) more.remove_suffix(1);
        joined += ' ';
        joined += more;
      }
      text = joined;
    }
    split_ws(strip_comment(text), tok);
    if (tok.empty()) continue;
    const string_view key = tok[0];
    if (key == "v") {
      const std::string name = "vertex " + num(out.vertices.size() + 1);
      if (tok.size() < 4)
        src.fail(line, name + ": expected at least 3 coordinates (v x y z), found " +
                           num(tok.size() - 1));
      if (out.vertices.size() == kMaxVertices)
        src.fail(line, "too many vertices (at most " + num(kMaxVertices) + ")");
      Vec<3> x;
      for (int a = 0; a < 3; ++a)
        x[a] = src.coordinate(tok[1 + a], line, name + ": " + kAxis[a] + " coordinate");
      out.vertices.push_back(x);
    } else if (key == "f" || key == "fo") {
      ++faces_seen;
      const std::string name = "face " + num(faces_seen);
      if (tok.size() < 4)
        src.fail(line, name + " has " + plural(tok.size() - 1, "corner", "corners") +
                           "; a face needs at least 3");
      const auto nv = static_cast<long long>(out.vertices.size());
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const string_view corner = tok[k].substr(0, tok[k].find('/'));
        const auto v = parse_int(corner);
        if (!v)
          src.fail(line, name + ": corner " + in_quotes(tok[k]) +
                             " does not start with an integer vertex number");
        long long index = 0;  // 0-based
        if (*v > 0) {
          index = *v - 1;
          if (index >= nv) forward.emplace_back(line, *v);
        } else if (*v < 0) {
          index = nv + *v;
          if (index < 0)
            src.fail(line, name + " references vertex " + std::string(corner) +
                               " (relative), which does not exist (only " +
                               plural(out.vertices.size(), "vertex is", "vertices are") +
                               " defined before this line)");
        } else {
          src.fail(line, name + ": vertex number 0 does not exist (OBJ numbers vertices from 1)");
        }
        if (index >= static_cast<long long>(kMaxVertices))
          src.fail(line, name + " references vertex " + std::string(corner) +
                             ", which does not exist (too large)");
        out.faces.corners.push_back(static_cast<std::uint32_t>(index));
      }
      out.faces.close();
      if (tag < 0) {
        const auto [it, inserted] = tag_of.emplace(group, static_cast<int>(names.size()));
        if (inserted) names.push_back(group);
        tag = it->second;
      }
      out.faces.tag.push_back(tag);
    } else if (key == "g" || key == "o") {
      groups = true;
      group = tok.size() > 1 ? join(tok, 1) : "default";
      tag = -1;
    }
    // Anything else (vt, vn, vp, l, p, s, usemtl, mtllib, free-form geometry) is not surface
    // geometry: skipped.
  }
  for (const auto& [line, v] : forward)
    if (v > static_cast<long long>(out.vertices.size()))
      src.fail(line, "a face references vertex " + std::to_string(v) + ", which does not exist (" +
                         numbering(out.vertices.size(), 1) + ")");
  if (out.faces.size() == 0)
    throw InputError(src.file() + ": no triangles: the file has " +
                     plural(out.vertices.size(), "vertex", "vertices") + " and no faces");
  out.tagged = groups;
  if (groups)
    out.tag_names = std::move(names);
  else
    out.faces.tag.clear();
  return out;
}

// ---------------------------------------------------------------------------------------------
// STL

/// STL corners -> indexed vertices: corners with equal coordinates become one vertex (0 and -0
/// are equal), numbered in the order of first appearance.
class Welder {
 public:
  explicit Welder(std::size_t expected) { index_.reserve(expected); }

  std::uint32_t add(const Vec<3>& x, std::vector<Vec<3>>& vertices) {
    Key k;
    for (int a = 0; a < 3; ++a) k[a] = std::bit_cast<std::uint64_t>(x[a] == 0 ? 0.0 : x[a]);
    const auto [it, inserted] = index_.emplace(k, static_cast<std::uint32_t>(vertices.size()));
    if (inserted) vertices.push_back(x);
    return it->second;
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (std::uint64_t v : k) {
        h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        h *= 0xff51afd7ed558ccdull;
      }
      return static_cast<std::size_t>(h ^ (h >> 33));
    }
  };
  std::unordered_map<Key, std::uint32_t, Hash> index_;
};

bool starts_with_solid(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size() && (is_blank(text[i]) || text[i] == '\n')) ++i;
  return lower(string_view(text).substr(i, 5)) == "solid";
}

Parsed read_stl_binary(const Source& src, std::uint32_t n) {
  const auto* data = reinterpret_cast<const unsigned char*>(src.text().data());
  const auto load_float = [&](std::size_t pos) {
    std::uint32_t bits = 0;
    for (int b = 3; b >= 0; --b) bits = (bits << 8) | data[pos + static_cast<std::size_t>(b)];
    return static_cast<double>(std::bit_cast<float>(bits));
  };
  if (n == 0) throw InputError(src.file() + ": no triangles: the binary STL header announces 0");
  Parsed out;
  Welder weld(n);
  out.vertices.reserve(n / 2 + 3);
  out.faces.corners.reserve(3 * std::size_t{n});
  out.faces.begin.reserve(std::size_t{n} + 1);
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t rec = 84 + 50 * f;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t pos = rec + 12 + 12 * k;  // after the normal
      Vec<3> x;
      for (std::size_t a = 0; a < 3; ++a) x[a] = load_float(pos + 4 * a);
      if (!is_finite<3>(x))
        src.fail(0, "facet " + num(f) + ", vertex " + num(k + 1) +
                        ": a coordinate is not finite (" + fmt(x[0]) + ", " + fmt(x[1]) + ", " +
                        fmt(x[2]) + "; binary STL, byte " + num(pos) + ")");
      out.faces.corners.push_back(weld.add(x, out.vertices));
    }
    out.faces.close();
  }
  return out;
}

Parsed read_stl_ascii(const Source& src) {
  if (src.blank_or_comments())
    throw InputError(src.file() + ": the file is empty (nothing but blanks)");
  Parsed out;
  Welder weld(src.text().size() / 200 + 16);
  LineCursor cur(src.text());
  string_view raw;
  std::vector<string_view> tok;
  enum class At { Outside, Solid, Facet, Loop, LoopDone };
  At at = At::Outside;
  std::string solid_name;
  std::size_t solid_line = 0, facet = 0, corners = 0;
  std::vector<std::string> solids;
  std::vector<int> facet_solid;
  const auto expected = [&]() -> std::string {
    switch (at) {
      case At::Outside:
        return "'solid'";
      case At::Solid:
        return "'facet normal' or 'endsolid'";
      case At::Facet:
        return "'outer loop'";
      case At::Loop:
        return corners < 3 ? "'vertex'" : "'endloop'";
      case At::LoopDone:
        return "'endfacet'";
    }
    return "";
  };
  while (cur.next(raw)) {
    split_ws(raw, tok);  // no comments in STL
    if (tok.empty()) continue;
    const std::string key = lower(tok[0]);
    const std::size_t line = cur.line();
    const auto unexpected = [&]() {
      src.fail(line, "unexpected " + in_quotes(tok[0]) + " (expected " + expected() + ")");
    };
    if (key == "solid") {
      if (at != At::Outside)
        src.fail(line, "'solid' inside solid " + in_quotes(solid_name) + " (line " +
                           num(solid_line) + "): missing 'endsolid'?");
      solid_name = join(tok, 1);
      solid_line = line;
      solids.push_back(solid_name);
      at = At::Solid;
    } else if (key == "facet") {
      if (at != At::Solid) unexpected();
      at = At::Facet;
      corners = 0;
    } else if (key == "outer") {
      if (at != At::Facet) unexpected();
      at = At::Loop;
    } else if (key == "vertex") {
      if (at != At::Loop) unexpected();
      const std::string name = "facet " + num(facet) + ", vertex " + num(corners + 1);
      if (corners == 3)
        src.fail(line, "facet " + num(facet) +
                           " has more than 3 vertices; STL facets are "
                           "triangles");
      if (tok.size() != 4)
        src.fail(line, name + ": expected 'vertex x y z', found " +
                           plural(tok.size(), "field", "fields"));
      Vec<3> x;
      for (int a = 0; a < 3; ++a)
        x[a] = src.coordinate(tok[1 + a], line, name + ": " + kAxis[a] + " coordinate");
      if (out.vertices.size() == kMaxVertices && corners == 0)
        src.fail(line, "too many vertices (at most " + num(kMaxVertices) + ")");
      out.faces.corners.push_back(weld.add(x, out.vertices));
      ++corners;
    } else if (key == "endloop") {
      if (at != At::Loop) unexpected();
      if (corners != 3)
        src.fail(line, "facet " + num(facet) + " has " + plural(corners, "vertex", "vertices") +
                           "; STL facets are triangles");
      at = At::LoopDone;
    } else if (key == "endfacet") {
      if (at != At::LoopDone) unexpected();
      out.faces.close();
      facet_solid.push_back(static_cast<int>(solids.size()) - 1);
      ++facet;
      at = At::Solid;
    } else if (key == "endsolid") {
      if (at != At::Solid) unexpected();
      at = At::Outside;
    } else {
      unexpected();
    }
  }
  if (at != At::Outside)
    src.fail(cur.line(), "unexpected end of file inside solid " + in_quotes(solid_name) +
                             " (line " + num(solid_line) + "): expected " + expected());
  if (facet == 0)
    throw InputError(src.file() + ": no triangles: the file has " +
                     plural(solids.size(), "solid", "solids") + " and no facets");
  if (solids.size() >= 2) {
    out.tagged = true;
    out.tag_names = std::move(solids);
    out.faces.tag = std::move(facet_solid);
  }
  return out;
}

Parsed read_stl(const Source& src) {
  const std::string& text = src.text();
  if (text.empty()) throw InputError(src.file() + ": the file is empty");
  const bool solid = starts_with_solid(text);
  if (text.size() >= 84) {
    const auto* d = reinterpret_cast<const unsigned char*>(text.data());
    const std::uint32_t n =
        static_cast<std::uint32_t>(d[80]) | static_cast<std::uint32_t>(d[81]) << 8 |
        static_cast<std::uint32_t>(d[82]) << 16 | static_cast<std::uint32_t>(d[83]) << 24;
    const std::size_t size = 84 + 50 * std::size_t{n};
    // A binary STL has exactly 84 + 50 n bytes; ASCII starts with "solid" (some binary
    // headers do too, hence the size test first). Bytes after the last facet are ignored.
    if (text.size() == size || (!solid && text.size() > size)) return read_stl_binary(src, n);
    if (!solid)
      src.fail(0, "binary STL: the header announces " + plural(n, "facet", "facets") + " (" +
                      num(size) + " bytes) but the file has " + num(text.size()) +
                      " bytes (truncated?; an ascii STL would start with 'solid')");
  } else if (!solid) {
    src.fail(0, "neither ascii STL (no 'solid' keyword) nor binary STL (" + num(text.size()) +
                    " bytes, shorter than the 84-byte header)");
  }
  return read_stl_ascii(src);
}

// ---------------------------------------------------------------------------------------------
// PLY

using detail::ply_integral;
using detail::ply_load;
using detail::ply_size;
using detail::ply_type;
using detail::PlyType;

using detail::PlyElement;
using detail::PlyFormat;
using detail::PlyProperty;
using Role = detail::PlyRole;

enum class PlyKind { Other, Vertex, Face, Strips };

PlyKind kind_of(const PlyElement& e) {
  if (e.name == "vertex") return PlyKind::Vertex;
  if (e.name == "face") return PlyKind::Face;
  if (e.name == "tristrips") return PlyKind::Strips;
  return PlyKind::Other;
}

/// The shared header (ply_header.h), then ours: one vertex element with scalar x, y, z; one
/// face and/or tristrips element each with an integer 'vertex_indices' (or 'vertex_index')
/// list; a face property 'tag', 'region' or 'label' (scalar) becomes the boundary tag.
struct PlyHeader : detail::PlyHeader {
  bool tagged = false;  // the face element has a tag property
};

PlyHeader read_ply_header(const Source& src) {
  PlyHeader h;
  static_cast<detail::PlyHeader&>(h) = detail::parse_ply_header(
      src.text(), [&](std::size_t line, const std::string& m) { src.fail(line, m); });
  bool have_vertex = false, have_faces = false;
  for (std::size_t k = 0; k < h.elements.size(); ++k) {
    PlyElement& e = h.elements[k];
    const PlyKind kind = kind_of(e);
    if (kind == PlyKind::Other) continue;
    for (std::size_t o = 0; o < k; ++o)
      if (h.elements[o].name == e.name)
        src.fail(e.line, "bad PLY header: a second " + e.name + " element");
    const auto has_role = [&](Role r) {
      return std::any_of(e.props.begin(), e.props.end(),
                         [&](const PlyProperty& q) { return q.role == r; });
    };
    for (auto& p : e.props) {
      if (kind == PlyKind::Vertex && (p.name == "x" || p.name == "y" || p.name == "z")) {
        if (p.list)
          src.fail(p.line, "bad PLY header: vertex property " + in_quotes(p.name) +
                               " is a list, expected a scalar");
        p.role = Role::Coord;
        p.axis = p.name[0] - 'x';
      } else if (kind != PlyKind::Vertex &&
                 (p.name == "vertex_indices" || p.name == "vertex_index") &&
                 !has_role(Role::Indices)) {
        if (!p.list)
          src.fail(p.line, "bad PLY header: " + e.name + " property " + in_quotes(p.name) +
                               " is not a list");
        if (!ply_integral(p.type))
          src.fail(p.line, "bad PLY header: " + e.name + " property " + in_quotes(p.name) +
                               " has the non-integer item type " +
                               in_quotes(detail::ply_type_name(p.type)));
        p.role = Role::Indices;
      } else if (kind == PlyKind::Face &&
                 (p.name == "tag" || p.name == "region" || p.name == "label") &&
                 !has_role(Role::Tag) && !p.list) {
        p.role = Role::Tag;
        h.tagged = true;
      }
    }
    if (kind == PlyKind::Vertex) {
      have_vertex = true;
      bool axis[3] = {false, false, false};
      for (const auto& p : e.props)
        if (p.role == Role::Coord) axis[p.axis] = true;
      if (!axis[0] || !axis[1] || !axis[2])
        src.fail(e.line, "bad PLY header: the vertex element lacks an x, y or z property");
    } else {
      have_faces = true;
      if (!has_role(Role::Indices))
        src.fail(e.line, "bad PLY header: the " + e.name +
                             " element has no 'vertex_indices' list property");
    }
  }
  if (!have_vertex) src.fail(h.body_line, "bad PLY header: no vertex element");
  if (!have_faces)
    src.fail(h.body_line, "bad PLY header: no face (or tristrips) element: not a surface");
  return h;
}

/// The data of one element instance, as the roles need it.
struct PlyInstance {
  Vec<3> x{};
  std::vector<double> indices;
  double tag = 0;
};

std::string instance_name(const PlyElement& e, std::size_t i) {
  switch (kind_of(e)) {
    case PlyKind::Vertex:
      return "vertex " + num(i);
    case PlyKind::Face:
      return "face " + num(i);
    case PlyKind::Strips:
      return "tristrips " + num(i);
    case PlyKind::Other:
      break;
  }
  return "element " + in_quotes(e.name) + " " + num(i);
}

/// Consumes the instances and builds the faces; checks indices once all vertices are known.
class PlyBuilder {
 public:
  PlyBuilder(const Source& src, const PlyHeader& h) : src_(src), h_(h) {
    for (const auto& e : h.elements)
      if (kind_of(e) == PlyKind::Vertex) out_.vertices.reserve(src.guess(e.count, 12));
    out_.tagged = h.tagged;
  }

  /// Instance i of element e, read from `line` (0 in binary data).
  void add(const PlyElement& e, std::size_t i, const PlyInstance& in, std::size_t line) {
    switch (kind_of(e)) {
      case PlyKind::Other:
        return;
      case PlyKind::Vertex:
        if (out_.vertices.size() == kMaxVertices)
          src_.fail(line, "too many vertices (at most " + num(kMaxVertices) + ")");
        out_.vertices.push_back(in.x);
        return;
      case PlyKind::Face: {
        if (in.indices.size() < 3)
          src_.fail(line, instance_name(e, i) + " has " +
                              plural(in.indices.size(), "corner", "corners") +
                              "; a face needs at least 3");
        push_face(in.indices.data(), in.indices.size(), e, i, line);
        if (h_.tagged) {
          if (in.tag != std::floor(in.tag) || in.tag < INT_MIN || in.tag > INT_MAX)
            src_.fail(line,
                      instance_name(e, i) + ": the tag " + fmt(in.tag) + " is not an integer");
          out_.faces.tag.push_back(static_cast<int>(in.tag));
        }
        return;
      }
      case PlyKind::Strips: {
        // Triangle k of a strip s: (s[k], s[k+1], s[k+2]), odd k swapped; -1 ends a strip.
        std::size_t start = 0;
        for (std::size_t j = 0; j <= in.indices.size(); ++j) {
          if (j < in.indices.size() && in.indices[j] != -1) continue;
          for (std::size_t k = start; k + 2 < j; ++k) {
            double t[3] = {in.indices[k], in.indices[k + 1], in.indices[k + 2]};
            if ((k - start) % 2 == 1) std::swap(t[0], t[1]);
            if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // a joint
            push_face(t, 3, e, i, line);
            if (h_.tagged) out_.faces.tag.push_back(0);
          }
          start = j + 1;
        }
        return;
      }
    }
  }

  Parsed finish() {
    const std::size_t nv = out_.vertices.size();
    for (const auto& c : checks_)
      if (c.index >= nv)
        src_.fail(c.line, instance_name(*c.element, c.instance) + " references vertex " +
                              num(c.index) + ", which does not exist (" + numbering(nv, 0) + ")");
    if (out_.faces.size() == 0)
      throw InputError(src_.file() + ": no triangles: the file has " +
                       plural(nv, "vertex", "vertices") + " and no faces");
    return std::move(out_);
  }

 private:
  /// Appends the face with corners v[0..n); an index beyond the vertices read so far is checked
  /// in finish(), when all are known (a face element may come before the vertex element).
  void push_face(const double* v, std::size_t n, const PlyElement& e, std::size_t i,
                 std::size_t line) {
    std::size_t largest = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (v[k] < 0 || v[k] >= static_cast<double>(kMaxVertices))
        src_.fail(line, instance_name(e, i) + " references vertex " + fmt(v[k]) +
                            ", which does not exist (" +
                            (v[k] < 0 ? std::string("vertex indices start at 0") : "too large") +
                            ")");
      const auto index = static_cast<std::uint32_t>(v[k]);
      largest = std::max<std::size_t>(largest, index);
      out_.faces.corners.push_back(index);
    }
    out_.faces.close();
    if (largest >= out_.vertices.size()) checks_.push_back({largest, line, &e, i});
  }

  struct Check {
    std::size_t index, line;
    const PlyElement* element;
    std::size_t instance;
  };
  const Source& src_;
  const PlyHeader& h_;
  Parsed out_;
  std::vector<Check> checks_;
};

Parsed read_ply_ascii(const Source& src, const PlyHeader& h) {
  PlyBuilder b(src, h);
  LineCursor cur(src.text(), h.body_offset, h.body_line);
  string_view line;
  std::vector<string_view> tok;
  PlyInstance in;
  for (const auto& e : h.elements)
    for (std::size_t i = 0; i < e.count && !e.props.empty(); ++i) {
      const auto fail = [&](const std::string& what) {
        src.fail(cur.line(), instance_name(e, i) + ": " + what);
      };
      do {
        if (!cur.next(line))
          src.fail(cur.line(), "unexpected end of file: expected " + instance_name(e, i) +
                                   " (the header at line " + num(e.line) + " announces " +
                                   num(e.count) + " " + e.name + " elements, " + num(i) + " read)");
        split_ws(line, tok);
      } while (tok.empty());
      std::size_t t = 0;
      const auto need = [&](std::size_t n, const PlyProperty& p) {
        if (tok.size() - t < n)
          fail("too few values for the properties in the header (" + num(tok.size()) +
               " on the line, property " + in_quotes(p.name) + " is missing)");
      };
      in.indices.clear();
      for (const auto& p : e.props) {
        need(1, p);
        if (p.list) {
          const auto n = parse_int(tok[t]);
          if (!n || *n < 0)
            fail("list length " + in_quotes(tok[t]) + " of property " + in_quotes(p.name) +
                 " is not a non-negative integer");
          ++t;
          need(static_cast<std::size_t>(*n), p);
          for (long long k = 0; k < *n; ++k, ++t) {
            if (p.role != Role::Indices) continue;
            const auto v = parse_int(tok[t]);
            if (!v) fail("vertex index " + in_quotes(tok[t]) + " is not an integer");
            in.indices.push_back(static_cast<double>(*v));
          }
          continue;
        }
        if (p.role == Role::Coord) {
          in.x[p.axis] = src.coordinate(tok[t], cur.line(),
                                        instance_name(e, i) + ": " + p.name + " coordinate");
        } else {
          const auto v = parse_double(tok[t]);
          if (!v)
            fail("property " + in_quotes(p.name) + " value " + in_quotes(tok[t]) +
                 " is not a number");
          if (p.role == Role::Tag) in.tag = *v;
        }
        ++t;
      }
      if (t != tok.size())
        fail("too many values for the properties in the header (expected " + num(t) + ", found " +
             num(tok.size()) + ")");
      b.add(e, i, in, cur.line());
    }
  while (cur.next(line))
    if (!trim(line).empty())
      src.fail(cur.line(),
               "unexpected content after the last element (more elements than "
               "the header announces?)");
  return b.finish();
}

Parsed read_ply_binary(const Source& src, const PlyHeader& h) {
  PlyBuilder b(src, h);
  const bool big = h.format == PlyFormat::BinaryBE;
  const auto* const data = reinterpret_cast<const unsigned char*>(src.text().data());
  const std::size_t end = src.text().size();
  std::size_t pos = h.body_offset;
  PlyInstance in;
  for (const auto& e : h.elements) {
    if (e.props.empty()) continue;  // no bytes, whatever the count
    for (std::size_t i = 0; i < e.count; ++i) {
      const auto truncated = [&]() {
        src.fail(0, "truncated binary data: the file ends in " + instance_name(e, i) +
                        " (the "
                        "header at line " +
                        num(e.line) + " announces " + num(e.count) + " " + e.name +
                        " elements; byte " + num(pos) + ")");
      };
      in.indices.clear();
      for (const auto& p : e.props) {
        if (p.list) {
          const std::size_t cs = ply_size(p.count_type);
          if (end - pos < cs) truncated();
          const double n = ply_load(data + pos, p.count_type, big);
          if (n < 0)
            src.fail(0, instance_name(e, i) + ": negative list length " + fmt(n) + " in property " +
                            in_quotes(p.name) + " (byte " + num(pos) + ")");
          pos += cs;
          const std::size_t is = ply_size(p.type);
          const auto items = static_cast<std::size_t>(n);
          if ((end - pos) / is < items) truncated();
          if (p.role == Role::Indices)
            for (std::size_t k = 0; k < items; ++k)
              in.indices.push_back(ply_load(data + pos + k * is, p.type, big));
          pos += items * is;
          continue;
        }
        const std::size_t s = ply_size(p.type);
        if (end - pos < s) truncated();
        if (p.role != Role::Skip) {
          const double v = ply_load(data + pos, p.type, big);
          if (p.role == Role::Coord) {
            if (!std::isfinite(v))
              src.fail(0, instance_name(e, i) + ": " + p.name + " coordinate " + fmt(v) +
                              " is not finite (binary data, byte " + num(pos) + ")");
            in.x[p.axis] = v;
          } else {
            in.tag = v;
          }
        }
        pos += s;
      }
      b.add(e, i, in, 0);
    }
  }
  return b.finish();
}

Parsed read_ply(const Source& src) {
  if (src.text().empty()) throw InputError(src.file() + ": the file is empty");
  const PlyHeader h = read_ply_header(src);
  return h.format == PlyFormat::Ascii ? read_ply_ascii(src, h) : read_ply_binary(src, h);
}

// ---------------------------------------------------------------------------------------------
// Parsed -> TriangleSurface

TriangleSurface finish(Parsed&& p, const std::string& path) {
  TriangleSurface s;
  s.source = path;
  s.vertices = std::move(p.vertices);
  s.triangles.reserve(p.faces.corners.size() / 3);
  for (std::size_t f = 0; f < p.faces.size(); ++f) {
    const std::size_t b = p.faces.begin[f];
    triangulate(s.vertices, p.faces.corners.data() + b, p.faces.begin[f + 1] - b, s.triangles);
    if (p.tagged) s.triangle_tag.resize(s.triangles.size(), p.faces.tag[f]);
  }
  if (p.tagged) {
    s.tag_names = std::move(p.tag_names);
  } else {
    s.triangle_tag = mesh::components(s);
  }
  return s;
}

}  // namespace

TriangleSurface read_surface(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  Parsed (*parse)(const Source&) = nullptr;
  if (ext == ".off")
    parse = &read_off;
  else if (ext == ".obj")
    parse = &read_obj;
  else if (ext == ".stl")
    parse = &read_stl;
  else if (ext == ".ply")
    parse = &read_ply;
  else
    throw ParameterError("cannot read a surface from " + path + ": unknown extension " +
                         (ext.empty() ? std::string("(none)") : in_quotes(ext)) +
                         " (expected .off, .obj, .stl or .ply)");
  const Source src(path, detail::read_text_file(path));
  const std::string& text = src.text();
  if (std::all_of(text.begin(), text.end(), [](char c) { return is_blank(c) || c == '\n'; }))
    throw InputError(path + ": the file is empty");
  return finish(parse(src), path);
}

}  // namespace treemesh::io
