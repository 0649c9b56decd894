// STL surfaces, ASCII (one or more solids) and binary, corners welded (surface_reader.h).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io::detail {

using std::string_view;

namespace {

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

/// One `vertex x y z` line of facet `facet` (its corner `corners` + 1): the welded corner.
void read_stl_vertex(const Source& src, std::size_t line, const std::vector<string_view>& tok,
                     std::size_t facet, std::size_t corners, Welder& weld, Parsed& out) {
  const std::string name = "facet " + num(facet) + ", vertex " + num(corners + 1);
  if (corners == 3)
    src.fail(line, "facet " + num(facet) + " has more than 3 vertices; STL facets are triangles");
  if (tok.size() != 4)
    src.fail(line,
             name + ": expected 'vertex x y z', found " + plural(tok.size(), "field", "fields"));
  Vec<3> x;
  for (int a = 0; a < 3; ++a)
    x[a] = src.coordinate(tok[1 + a], line, name + ": " + kAxis[a] + " coordinate");
  if (out.vertices.size() == kMaxVertices && corners == 0)
    src.fail(line, "too many vertices (at most " + num(kMaxVertices) + ")");
  out.faces.corners.push_back(weld.add(x, out.vertices));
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
      read_stl_vertex(src, line, tok, facet, corners, weld, out);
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

}  // namespace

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

}  // namespace treemesh::io::detail
