#pragma once
/// @file mesh_formats.h
/// Internal to io: what the mesh file formats (vtu_mesh_format.cpp, msh_format.cpp,
/// node_format.cpp, medit_format.cpp) share behind the front door mesh_file.h. Every reader fills
/// one format-neutral `RawMesh` (points in 3D, lines, triangles and tetrahedra with one tag
/// each), from which read_mesh<Dim> picks the cells and facets of its dimension and
/// mesh_file_dimension decides the dimension, so the two always agree. Every writer goes through
/// one OutputTransaction, so a format's files appear together or not at all.

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "treemesh/core/vec.h"
#include "treemesh/geometry/simplex_mesh.h"
#include "treemesh/io/detail/text_out.h"
#include "treemesh/io/mesh_file.h"

namespace treemesh::io::detail {

enum class Format { kVtu, kMsh, kNode, kMedit };

/// The extension of `path`, lower case, with its dot ("" when none).
std::string lower_extension(const std::string& path);
/// "DIR/BASE.node" or "DIR/BASE.ele" -> "DIR/BASE".
std::string strip_extension(const std::string& path);
/// The format of `path`'s extension. @throws ParameterError naming `action` and the extension.
Format format_of(const std::string& path, const char* action);

// ---------------------------------------------------------------------------------------------
// Reading: the format-neutral raw mesh

template <std::size_t N>
struct Elements {
  std::vector<std::array<std::uint32_t, N>> v;
  std::vector<int> tag;
  std::vector<std::uint64_t> order;  // sort key (element tag for .msh), else position
  void add(const std::array<std::uint32_t, N>& e, int t, std::uint64_t key) {
    v.push_back(e);
    tag.push_back(t);
    order.push_back(key);
  }
  /// Stable sort by `order`.
  void sort() {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return order[a] < order[b]; });
    Elements s;
    for (std::size_t i : idx) s.add(v[i], tag[i], order[i]);
    *this = std::move(s);
  }
};

/// A mesh file as read, before the dimension is chosen.
struct RawMesh {
  std::vector<Vec<3>> points;
  int declared_dim = 0;  // 0 = the format does not say
  Elements<2> lines;
  Elements<3> triangles;
  Elements<4> tetrahedra;
  std::array<std::size_t, 4> other{0, 0, 0, 0};  // non-simplex elements by dimension
  std::array<std::string, 4> other_kind;         // the first such kind per dimension
  /// Names of the tags per dimension of the elements they tag (tag -> name), where the file
  /// names them (.msh $PhysicalNames, .vtu FieldData region_names / marker_names).
  std::array<std::map<int, std::string>, 4> tag_names;
  void add_other(int dim, std::string kind) {
    if (dim < 0 || dim > 3) return;
    if (other[dim]++ == 0) other_kind[dim] = std::move(kind);
  }
};

/// A region or marker name as every format can hold it: '"', '<', '>', '&' and control
/// characters become '_' (.msh quotes names; VTK writes them into XML attributes unescaped).
inline std::string safe_name(std::string name) {
  for (char& c : name)
    if (c == '"' || c == '<' || c == '>' || c == '&' || static_cast<unsigned char>(c) < 0x20)
      c = '_';
  return name;
}

/// The name table of the text formats without a place for names (Medit, TetGen/Triangle): one
/// comment line per named tag, `# region R "NAME"` / `# marker K "NAME"` (docs/cli.md).
template <int Dim>
void put_name_table(TextOut& out, const mesh::SimplexMesh<Dim>& m, bool regions, bool markers) {
  const auto table = [&](const char* what, const std::map<int, std::string>& names) {
    for (const auto& [tag, name] : names) {
      if (name.empty()) continue;
      const std::string clean = safe_name(name);
      out.put("# ").put(what).put(' ').num(tag).put(" \"").put(clean).put("\"\n");
    }
  };
  if (regions) table("region", m.region_names);
  if (markers) table("marker", m.marker_names);
}

template <int Dim>
void write_vtu(const mesh::SimplexMesh<Dim>& m, const std::string& path,
               const MeshWriteOptions& opt);
template <int Dim>
void write_msh(const mesh::SimplexMesh<Dim>& m, const std::string& path, bool binary);
template <int Dim>
void write_node(const mesh::SimplexMesh<Dim>& m, const std::string& path,
                const MeshWriteOptions& opt);
template <int Dim>
void write_medit(const mesh::SimplexMesh<Dim>& m, const std::string& path);

RawMesh read_vtu(const std::string& path);
RawMesh read_msh(const std::string& path);
RawMesh read_node(const std::string& path);
RawMesh read_medit(const std::string& path);

}  // namespace treemesh::io::detail
