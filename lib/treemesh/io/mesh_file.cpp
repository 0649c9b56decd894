// Simplex meshes to and from files (mesh_file.h): the front door. It picks the format by the
// extension and hands over to one file per format (vtu_mesh_format.cpp, msh_format.cpp,
// node_format.cpp, medit_format.cpp; what they share: detail/mesh_formats.h).
#include "treemesh/io/mesh_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/detail/mesh_formats.h"
#include "treemesh/io/vtk_collection.h"

namespace treemesh::io {

namespace fs = std::filesystem;
using mesh::SimplexMesh;

namespace detail {

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

Format format_of(const std::string& path, const char* action) {
  const std::string e = lower_extension(path);
  if (e == ".vtu") return Format::kVtu;
  if (e == ".msh") return Format::kMsh;
  if (e == ".node" || e == ".ele") return Format::kNode;
  if (e == ".mesh") return Format::kMedit;
  throw ParameterError(std::string("cannot ") + action + " " + path + ": unknown mesh extension '" +
                       e + "' (known: .vtu, .msh, .node, .ele, .mesh)");
}

/// "DIR/BASE.node" or "DIR/BASE.ele" -> "DIR/BASE".
std::string strip_extension(const std::string& path) {
  const std::string e = fs::path(path).extension().string();
  return path.substr(0, path.size() - e.size());
}

}  // namespace detail

namespace {

using detail::Format;
using detail::lower_extension;
using detail::RawMesh;
using detail::strip_extension;

template <int Dim>
void check_writable(const SimplexMesh<Dim>& m, const std::string& path) {
  const std::string pre = "cannot write " + path + ": ";
  const std::size_t nv = m.vertices.size();
  if (m.cell_region.size() != m.cells.size())
    throw InputError(pre + "cell_region has " + std::to_string(m.cell_region.size()) +
                     " entries for " + std::to_string(m.cells.size()) + " cells");
  if (m.boundary_marker.size() != m.boundary.size())
    throw InputError(pre + "boundary_marker has " + std::to_string(m.boundary_marker.size()) +
                     " entries for " + std::to_string(m.boundary.size()) + " boundary facets");
  for (std::size_t v = 0; v < nv; ++v)
    if (!is_finite<Dim>(m.vertices[v]))
      throw InputError(pre + "vertex " + std::to_string(v) + " " + to_string<Dim>(m.vertices[v]) +
                       " is not finite");
  // Every vertex that the simplices (cells or boundary facets, called `what`) refer to exists.
  const auto check_refs = [&](const auto& simplices, const char* what) {
    for (std::size_t i = 0; i < simplices.size(); ++i)
      for (auto v : simplices[i])
        if (v >= nv)
          throw InputError(pre + what + " " + std::to_string(i) + " refers to vertex " +
                           std::to_string(v) + ", but the mesh has " + std::to_string(nv) +
                           " vertices");
  };
  check_refs(m.cells, "cell");
  check_refs(m.boundary, "boundary facet");
}

/// The caller's .vtu arrays (MeshWriteOptions::vtu_arrays): values, names, sizes.
void check_vtu_arrays(const std::vector<VtuIntArray>& arrays, std::size_t cells,
                      std::size_t vertices, const std::string& path) {
  const std::string pre = "cannot write " + path + ": ";
  std::set<std::string> names = {"region", "min_angle", "max_angle", "quality", "marker"};
  for (const auto& a : arrays) {
    if (!a.int32 == !a.int64)
      throw ParameterError(pre + "vtu array \"" + a.name + "\" needs exactly one of int32, int64");
    if (a.name.empty() || detail::safe_name(a.name) != a.name || !names.insert(a.name).second)
      throw ParameterError(pre + "vtu array name \"" + a.name +
                           "\" is empty, reserved, repeated or not XML-safe");
    const std::size_t n = a.int32 ? a.int32->size() : a.int64->size();
    const std::size_t want = a.per_point ? vertices : cells;
    if (n != want)
      throw InputError(pre + "vtu array \"" + a.name + "\" has " + std::to_string(n) +
                       " values for " + std::to_string(want) +
                       (a.per_point ? " vertices" : " cells"));
  }
}

RawMesh read_raw(const std::string& path) {
  switch (detail::format_of(path, "read")) {
    case Format::kVtu: return detail::read_vtu(path);
    case Format::kMsh: return detail::read_msh(path);
    case Format::kNode: return detail::read_node(path);
    case Format::kMedit: return detail::read_medit(path);
  }
  return {};
}

/// (min z, max z) over the points; (0, 0) when there are none.
std::pair<double, double> z_range(const RawMesh& raw) {
  if (raw.points.empty()) return {0, 0};
  double lo = raw.points[0][2], hi = lo;
  for (const auto& p : raw.points) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
  return {lo, hi};
}

std::string fmt(double x) {
  char s[32];
  auto r = std::to_chars(s, s + sizeof s, x);
  return std::string(s, r.ptr);
}

template <int Dim>
SimplexMesh<Dim> to_mesh(const std::string& path, RawMesh&& raw) {
  SimplexMesh<Dim> m;
  if (raw.other[Dim] > 0)
    throw InputError(path + " has " + std::to_string(raw.other[Dim]) + " " + raw.other_kind[Dim] +
                     " of dimension " + std::to_string(Dim) + ": only " +
                     (Dim == 2 ? "triangles" : "tetrahedra") + " are supported");
  if constexpr (Dim == 2) {
    if (!raw.tetrahedra.v.empty())
      throw InputError(path + " is a 3D mesh (" + std::to_string(raw.tetrahedra.v.size()) +
                       " tetrahedra), not a 2D one");
    if (raw.triangles.v.empty() && raw.other[3] > 0)
      throw InputError(path + " is a 3D mesh (" + std::to_string(raw.other[3]) + " " +
                       raw.other_kind[3] + "), not a 2D one");
    const auto [zlo, zhi] = z_range(raw);
    if (zlo != zhi)
      throw InputError(path + ": the z coordinates vary from " + fmt(zlo) + " to " + fmt(zhi) +
                       ": a triangle surface in 3D is not a 2D mesh");
    m.vertices.reserve(raw.points.size());
    for (const auto& p : raw.points) m.vertices.push_back({p[0], p[1]});
    m.cells = std::move(raw.triangles.v);
    m.cell_region = std::move(raw.triangles.tag);
    m.boundary = std::move(raw.lines.v);
    m.boundary_marker = std::move(raw.lines.tag);
    m.region_names = std::move(raw.tag_names[2]);
    m.marker_names = std::move(raw.tag_names[1]);
  } else {
    if (raw.tetrahedra.v.empty() && !raw.triangles.v.empty())
      throw InputError(path + " has no tetrahedra, only " +
                       std::to_string(raw.triangles.v.size()) +
                       " triangles: a 2D mesh or a surface, not a 3D mesh");
    m.vertices = std::move(raw.points);
    m.cells = std::move(raw.tetrahedra.v);
    m.cell_region = std::move(raw.tetrahedra.tag);
    m.boundary = std::move(raw.triangles.v);
    m.boundary_marker = std::move(raw.triangles.tag);
    m.region_names = std::move(raw.tag_names[3]);
    m.marker_names = std::move(raw.tag_names[2]);
  }
  return m;
}

}  // namespace


std::string boundary_vtu_path_for(const std::string& vtu_path) {
  return companion_vtu_path(vtu_path, "_boundary");
}

namespace {

/// OUT.vtu + OUT_boundary.vtu, and OUT.pvd naming both when options.collection_file: one
/// transaction (the .vtu writer's joins it through an OutputScope), so the three appear
/// together or not at all.
template <int Dim>
void write_vtu_with_collection(const SimplexMesh<Dim>& m, const std::string& path,
                               const MeshWriteOptions& options) {
  if (!options.boundary_file || !options.collection_file) {
    detail::write_vtu(m, path, options);
    return;
  }
  OutputTransaction tx;
  const std::string pvd = collection_path_for(path);
  write_collection(tx.add(pvd), pvd, {{"volume", path}, {"boundary", boundary_vtu_path_for(path)}});
  {
    const OutputScope scope(tx);  // the .vtu files join tx: the three are named together
    detail::write_vtu(m, path, options);
  }
  tx.commit();
}

}  // namespace

template <int Dim>
void write_mesh(const SimplexMesh<Dim>& m, const std::string& path,
                const MeshWriteOptions& options) {
  const Format f = detail::format_of(path, "write");
  check_writable(m, path);
  switch (f) {
    case Format::kVtu:
      check_vtu_arrays(options.vtu_arrays, m.cells.size(), m.vertices.size(), path);
      write_vtu_with_collection(m, path, options);
      break;
    case Format::kMsh: detail::write_msh(m, path, options.binary); break;
    case Format::kNode: detail::write_node(m, path, options); break;
    case Format::kMedit: detail::write_medit(m, path); break;
  }
}

template <int Dim>
SimplexMesh<Dim> read_mesh(const std::string& path) {
  return to_mesh<Dim>(path, read_raw(path));
}

int mesh_file_dimension(const std::string& path) {
  const RawMesh raw = read_raw(path);
  if (!raw.tetrahedra.v.empty() || (raw.triangles.v.empty() && raw.other[3] > 0)) return 3;
  if (!raw.triangles.v.empty() || raw.other[2] > 0) {
    const auto [zlo, zhi] = z_range(raw);
    if (zlo != zhi)
      throw InputError(path + ": a triangle surface in 3D (z varies from " + fmt(zlo) + " to " +
                       fmt(zhi) + "), neither a 2D nor a 3D mesh");
    return 2;
  }
  return raw.declared_dim ? raw.declared_dim : 2;
}

template void write_mesh<2>(const SimplexMesh<2>&, const std::string&, const MeshWriteOptions&);
template void write_mesh<3>(const SimplexMesh<3>&, const std::string&, const MeshWriteOptions&);
template SimplexMesh<2> read_mesh<2>(const std::string&);
template SimplexMesh<3> read_mesh<3>(const std::string&);

}  // namespace treemesh::io
