// Triangle-surface readers, the front door (surface_reader.h): the extension picks the parser
// (off_reader.cpp, obj_reader.cpp, stl_reader.cpp, ply_surface_reader.cpp; what they share:
// detail/surface_parse.h), the faces become triangles here. The whole file is read into memory and parsed with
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

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>

#include "treemesh/core/error.h"
#include "treemesh/geometry/surface_edges.h"
#include "treemesh/io/detail/mesh_formats.h"
#include "treemesh/io/detail/surface_parse.h"

namespace treemesh::io {

namespace {

using mesh::TriangleSurface;
using namespace detail;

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
  if (p.orient) mesh::orient_consistently(s);
  if (p.tagged) {
    s.tag_names = std::move(p.tag_names);
  } else {
    s.triangle_tag = mesh::components(s);
  }
  return s;
}

/// A Gmsh .msh surface mesh: its triangles, tagged by physical group (else by elementary
/// entity), named by $PhysicalNames.
Parsed read_msh_surface(const std::string& path) {
  RawMesh raw = read_msh(path);
  if (raw.triangles.v.empty())
    throw InputError(path + ": no triangles" +
                     (raw.tetrahedra.v.empty() ? std::string()
                                               : " (a volume mesh without its boundary triangles)") +
                     ": a surface mesh is needed");
  Parsed p;
  p.vertices = std::move(raw.points);
  p.orient = true;
  p.tagged = true;
  for (std::size_t t = 0; t < raw.triangles.v.size(); ++t) {
    for (auto v : raw.triangles.v[t]) p.faces.corners.push_back(v);
    p.faces.close();
    p.faces.tag.push_back(raw.triangles.tag[t]);
  }
  constexpr int kMaxNamedTag = 1 << 20;
  for (const auto& [tag, name] : raw.tag_names[2]) {
    if (tag < 0 || tag >= kMaxNamedTag)
      throw InputError(path + ": physical surface " + std::to_string(tag + 1) + " (\"" + name +
                       "\") has a tag above " + std::to_string(kMaxNamedTag) +
                       ", the largest a named surface group may have");
    if (p.tag_names.size() <= static_cast<std::size_t>(tag)) p.tag_names.resize(tag + 1);
    p.tag_names[static_cast<std::size_t>(tag)] = name;
  }
  return p;
}

}  // namespace

TriangleSurface read_surface(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".msh") return finish(read_msh_surface(path), path);
  Parsed (*parse)(const Source&) = nullptr;
  if (ext == ".off")
    parse = &read_off;
  else if (ext == ".obj")
    parse = &read_obj;
  else if (ext == ".stl")
    parse = &read_stl;
  else if (ext == ".ply")
    parse = &read_ply;
  else if (ext == ".smesh")
    parse = [](const Source& src) { return read_tetgen_plc(src, false); };
  else if (ext == ".poly")
    parse = [](const Source& src) { return read_tetgen_plc(src, true); };
  else
    throw ParameterError("cannot read a surface from " + path + ": unknown extension " +
                         (ext.empty() ? std::string("(none)") : in_quotes(ext)) +
                         " (expected .off, .obj, .stl, .ply, .smesh, .poly or .msh)");
  const Source src(path, detail::read_text_file(path));
  const std::string& text = src.text();
  if (std::all_of(text.begin(), text.end(), [](char c) { return is_blank(c) || c == '\n'; }))
    throw InputError(path + ": the file is empty");
  return finish(parse(src), path);
}

}  // namespace treemesh::io
