// Wavefront OBJ surfaces with groups (surface_reader.h has the format).
#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io::detail {

using std::string_view;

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

}  // namespace treemesh::io::detail
