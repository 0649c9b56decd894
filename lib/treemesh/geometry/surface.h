#pragma once
/// @file surface.h
/// A closed triangle surface: the 3D mesher's input (read by io/surface_reader.h, checked by
/// surface/surface_check.h). Triangles index into `vertices`; `triangle_tag` carries the face group
/// each triangle came from (OBJ `g`/`o` groups, multi-solid STL, a PLY face property), or the
/// connected component when the file has no groups; `tag_names` names the tags when the file did.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/core/vec.h"

namespace treemesh::mesh {

struct TriangleSurface {
  std::vector<Vec<3>> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// #triangles: the triangle's group, or without groups its connected component
  /// (mesh::components in surface_check.h; the rules per format: io/surface_reader.h).
  std::vector<int> triangle_tag;
  std::vector<std::string> tag_names;   ///< tag -> name, when the file named its groups
  std::string source;                   ///< file name, for messages ("" when built in code)
};

/// The group of triangle t: its tag, 0 past the end of triangle_tag.
inline int tag_of(const TriangleSurface& s, std::size_t t) {
  return t < s.triangle_tag.size() ? s.triangle_tag[t] : 0;
}

/// Do all triangles carry one tag (an untagged file of one component, or one group)? O(T).
inline bool single_group(const TriangleSurface& s) {
  for (std::size_t t = 1; t < s.triangles.size(); ++t)
    if (tag_of(s, t) != tag_of(s, 0)) return false;
  return true;
}

}  // namespace treemesh::mesh
