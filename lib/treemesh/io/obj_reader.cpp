// Wavefront OBJ surfaces with groups (surface_reader.h has the format).
#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io::detail {

using std::string_view;

namespace {

/// Face groups named by one kind of statement (`g`/`o`, or `usemtl`): tags numbered in the order
/// of the groups' first faces; a group reopened later keeps its tag.
class GroupTable {
 public:
  /// A statement of this kind names the group of the faces that follow.
  void open(std::string name) {
    seen_ = true;
    group_ = std::move(name);
    tag_ = -1;
  }
  /// The tag of the next face.
  int face_tag() {
    if (tag_ < 0) {
      const auto [it, inserted] = tag_of_.emplace(group_, static_cast<int>(names_.size()));
      if (inserted) names_.push_back(group_);
      tag_ = it->second;
    }
    return tag_;
  }
  bool seen() const { return seen_; }
  std::vector<std::string>& names() { return names_; }

 private:
  std::vector<std::string> names_;  // tag -> group name
  std::unordered_map<std::string, int> tag_of_;
  std::string group_ = "default";
  int tag_ = -1;  // the tag of group_, once it has a face
  bool seen_ = false;
};

/// Reads the corners of face `name` (tok[1..]) into out.faces; a corner that names a vertex not
/// defined yet goes to `forward` (checked at the end).
void read_face(const Source& src, std::size_t line, const std::vector<string_view>& tok,
               const std::string& name, Parsed& out,
               std::vector<std::pair<std::size_t, long long>>& forward) {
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
}

/// Reads vertex `v x y z` into out.vertices.
void read_vertex(const Source& src, std::size_t line, const std::vector<string_view>& tok,
                 Parsed& out) {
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
}

}  // namespace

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
  GroupTable groups, materials;  // by `g`/`o`, by `usemtl`
  std::vector<int> material_tag;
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
      read_vertex(src, line, tok, out);
    } else if (key == "f" || key == "fo") {
      read_face(src, line, tok, "face " + num(++faces_seen), out, forward);
      out.faces.tag.push_back(groups.face_tag());
      material_tag.push_back(materials.face_tag());
    } else if (key == "g" || key == "o") {
      groups.open(tok.size() > 1 ? join(tok, 1) : "default");
    } else if (key == "usemtl") {
      materials.open(tok.size() > 1 ? join(tok, 1) : "default");
    }
    // Anything else (vt, vn, vp, l, p, s, mtllib, free-form geometry) is not surface geometry:
    // skipped.
  }
  for (const auto& [line, v] : forward)
    if (v > static_cast<long long>(out.vertices.size()))
      src.fail(line, "a face references vertex " + std::to_string(v) + ", which does not exist (" +
                         numbering(out.vertices.size(), 1) + ")");
  if (out.faces.size() == 0)
    throw InputError(src.file() + ": no triangles: the file has " +
                     plural(out.vertices.size(), "vertex", "vertices") + " and no faces");
  // Groups by g/o when the file has such a statement, else by usemtl, else none.
  out.tagged = groups.seen() || materials.seen();
  if (groups.seen()) {
    out.tag_names = std::move(groups.names());
  } else if (materials.seen()) {
    out.faces.tag = std::move(material_tag);
    out.tag_names = std::move(materials.names());
  } else {
    out.faces.tag.clear();
  }
  return out;
}

}  // namespace treemesh::io::detail
