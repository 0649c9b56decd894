#pragma once
/// @file surface_parse.h
/// Internal to io: what the surface parsers (off_reader.cpp, obj_reader.cpp, stl_reader.cpp,
/// ply_surface_reader.cpp) share behind the front door surface_reader.h: the file as text with
/// its name for messages, the faces (polygons) a parser produces, message helpers, and the
/// polygon triangulation (surface_polygons.cpp).

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/vec.h"
#include "treemesh/io/text_tokens.h"

namespace treemesh::io::detail {

using Triangle = std::array<std::uint32_t, 3>;

inline constexpr std::size_t kMaxVertices = UINT32_MAX;  // vertex indices are std::uint32_t

inline std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

inline std::string fmt(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

inline std::string num(std::size_t i) { return std::to_string(i); }

inline std::string plural(std::size_t n, const char* one, const char* many) {
  return num(n) + " " + (n == 1 ? one : many);
}

/// The fields from `from` on, joined by single blanks (group and solid names).
inline std::string join(const std::vector<std::string_view>& tok, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < tok.size(); ++i) {
    if (i > from) s += ' ';
    s += tok[i];
  }
  return s;
}

inline const char* const kAxis[3] = {"x", "y", "z"};

/// "vertices are numbered 0..7" / "there are no vertices", for index errors.
inline std::string numbering(std::size_t nv, long long base) {
  if (nv == 0) return "the file has no vertices";
  return "vertices are numbered " + std::to_string(base) + ".." +
         std::to_string(static_cast<long long>(nv) - 1 + base);
}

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
  bool orient = false;  // the format does not orient faces: orient them consistently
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
  double coordinate(std::string_view tok, std::size_t line, const std::string& what) const {
    const auto v = parse_double(tok);
    if (!v) fail(line, what + " " + in_quotes(tok) + " is not a number");
    if (!std::isfinite(*v)) fail(line, what + " " + in_quotes(tok) + " is not finite");
    return *v;
  }

  /// A count in a header: a non-negative integer.
  std::size_t count(std::string_view tok, std::size_t line, const std::string& what) const {
    const auto v = parse_int(tok);
    if (!v || *v < 0) fail(line, what + " " + in_quotes(tok) + " is not a non-negative integer");
    return static_cast<std::size_t>(*v);
  }

  /// True when the text is nothing but blanks and '#' comments.
  bool blank_or_comments() const {
    LineCursor cur(text_);
    std::vector<std::string_view> tok;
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

/// Appends the triangles of the polygon with corners c[0..n) to `out` (surface_reader.h: a fan
/// when convex, else ear clipping with exact predicates).
void triangulate(const std::vector<Vec<3>>& vertices, const std::uint32_t* c, std::size_t n,
                 std::vector<Triangle>& out);

Parsed read_off(const Source& src);
Parsed read_obj(const Source& src);
Parsed read_stl(const Source& src);
Parsed read_ply(const Source& src);
/// TetGen .smesh (poly = false) or 3D .poly (poly = true).
Parsed read_tetgen_plc(const Source& src, bool poly);

}  // namespace treemesh::io::detail
